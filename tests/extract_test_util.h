// Test helpers for extraction and reshaping: synthetic, exactly seamless
// parametrizations with known structure, uniform curvature classes, and polygon-mesh checks.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/mesh.h"
#include "curvature/curvature.h"
#include "curvature/metric.h"
#include "extract/extract.h"
#include "generate/generators.h"
#include "param/param.h"

namespace dupin::testutil {

constexpr double kPi = std::numbers::pi;

//! Rounds to a multiple of 2⁻²⁴: sums with integers stay exact, so transitions are bit-exact.
inline double snap(double x) { return std::ldexp(std::round(std::ldexp(x, 24)), -24); }
inline Vec2 snap(const Vec2& p) { return Vec2(snap(p[0]), snap(p[1])); }

//! Lattice coordinates of a plane point: (a, b) = B⁻¹ P with B = [[1, ½], [0, √3/2]].
inline Vec2 plane_to_lattice(const Vec2& P) {
  return Vec2(P[0] - P[1] / std::sqrt(3.0), 2.0 * P[1] / std::sqrt(3.0));
}

//! Fills rotation / translation / is_cut from per-corner lattice coordinates: for every interior
//! half-edge finds k, t with uv_g = R^k uv_f + t exactly on both shared vertices.
inline ParamResult param_from_corners(const TriMesh& m, const TriTopology& t,
                                      std::vector<std::array<Vec2, 3>> uv,
                                      std::vector<Singularity> sing = {}) {
  ParamResult p;
  const int nf = m.num_faces();
  p.uv = std::move(uv);
  p.rotation.assign(3 * nf, 0);
  p.translation.assign(3 * nf, Vec2i(0, 0));
  p.is_cut.assign(t.num_edges(), 0);
  for (int h = 0; h < 3 * nf; ++h) {
    const int o = t.opposite[h];
    if (o < 0) continue;
    const int f = h / 3, g = o / 3;
    const Vec2 af = p.uv[f][h % 3], bf = p.uv[f][(h % 3 + 1) % 3];
    const Vec2 ag = p.uv[g][(o % 3 + 1) % 3], bg = p.uv[g][o % 3];
    bool found = false;
    for (int k = 0; k < 6 && !found; ++k) {
      const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
      const Vec2 d1 = ag - R * af, d2 = bg - R * bf;
      if (d1 == d2 && d1[0] == std::round(d1[0]) && d1[1] == std::round(d1[1])) {
        p.rotation[h] = k;
        p.translation[h] = Vec2i(int(d1[0]), int(d1[1]));
        found = true;
      }
    }
    if (!found) throw std::runtime_error("param_from_corners: half-edge " + std::to_string(h) + " has no exact transition");
    if (p.rotation[h] != 0 || p.translation[h] != Vec2i(0, 0)) p.is_cut[t.edge_of[h]] = 1;
  }
  p.singularities = std::move(sing);
  return p;
}

inline bool all_ccw(const ParamResult& p) {
  for (const auto& P : p.uv) {
    const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0];
    if (e1[0] * e2[1] - e1[1] * e2[0] <= 0) return false;
  }
  return true;
}

//! Planar square [-1, 1]² in z = 0, n×n quads split along alternating diagonals; interior
//! vertices jittered by up to `jitter` of a cell (seeded) so no special alignment remains.
inline TriMesh make_square(int n, double jitter = 0.0, unsigned seed = 1) {
  TriMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const double h = 2.0 / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = -1 + i * h, y = -1 + j * h;
      if (i > 0 && i < n && j > 0 && j < n) x += jitter * h * U(rng), y += jitter * h * U(rng);
      m.V.emplace_back(x, y, 0.0);
    }
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        m.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.F.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.F.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return m;
}

//! Linear parametrization of a planar mesh: lattice coords of Rot(angle)·(x, y)/h + offset, then
//! an exact lattice rotation R^k.
inline ParamResult planar_param(const TriMesh& m, const TriTopology& t, double h, double angle,
                                Vec2 offset, int k = 0) {
  const Eigen::Matrix2d Rk = lattice_rotation(k).cast<double>();
  const Eigen::Matrix2d rot = Eigen::Rotation2Dd(angle).toRotationMatrix();
  std::vector<Vec2> uvv(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec2 P = rot * Vec2(m.V[v][0], m.V[v][1]) / h;
    uvv[v] = Rk * snap(plane_to_lattice(P) + offset);
  }
  std::vector<std::array<Vec2, 3>> uv(m.num_faces());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) uv[f][i] = uvv[m.F[f][i]];
  return param_from_corners(m, t, uv);
}

//! Torus from the generator with (φ, θ) per vertex; (a, b) = (φ/2π)·v1 + (θ/2π)·v2 (+ offset),
//! v1, v2 integer: an aligned, exactly seamless param with pure-translation seams.
inline ParamResult torus_param(const TriMesh& m, const TriTopology& t, double R, Vec2i v1, Vec2i v2,
                               Vec2 offset = Vec2::Zero()) {
  std::vector<Vec2> sw(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec3& p = m.V[v];
    double phi = std::atan2(p[1], p[0]), theta = std::atan2(p[2], std::hypot(p[0], p[1]) - R);
    if (phi < 0) phi += 2 * kPi;
    if (theta < 0) theta += 2 * kPi;
    sw[v] = Vec2(phi, theta);
  }
  for (int flip = 0; flip < 2; ++flip) {
    const Vec2i w2 = flip ? Vec2i(-v2) : v2;
    Eigen::Matrix2d L;
    L.col(0) = v1.cast<double>() / (2 * kPi);
    L.col(1) = w2.cast<double>() / (2 * kPi);
    std::vector<std::array<Vec2, 3>> uv(m.num_faces());
    for (int f = 0; f < m.num_faces(); ++f) {
      const Vec2 s0 = sw[m.F[f][0]];
      for (int i = 0; i < 3; ++i) {
        const Vec2 si = sw[m.F[f][i]];
        // Periods are added as exact integer vectors after snapping: seams are bit-exact.
        Vec2 a = snap(L * si + offset);
        a += std::round((s0[0] - si[0]) / (2 * kPi)) * v1.cast<double>();
        a += std::round((s0[1] - si[1]) / (2 * kPi)) * w2.cast<double>();
        uv[f][i] = a;
      }
    }
    ParamResult p = param_from_corners(m, t, uv);
    if (all_ccw(p)) return p;
  }
  throw std::runtime_error("torus_param: no orientation gives a CCW parametrization");
}

//! Cylinder from the generator: hex edges e0 (the "vertical" edge) run around the axis, m_around
//! hexagon columns around; scale chosen so the period is the lattice vector (−m, 2m).
inline ParamResult cylinder_param(const TriMesh& m, const TriTopology& t, double r, int m_around,
                                  Vec2 offset = Vec2::Zero(), int k = 0) {
  std::vector<Vec2> sw(m.num_vertices());
  for (int v = 0; v < m.num_vertices(); ++v) {
    double phi = std::atan2(m.V[v][1], m.V[v][0]);
    if (phi < 0) phi += 2 * kPi;
    sw[v] = Vec2(m.V[v][2], phi);
  }
  const double per_unit = std::sqrt(3.0) * m_around / (2 * kPi);  // plane units per radian
  const double s_z = per_unit / r;                                 // same scale along the axis
  for (int flip = 0; flip < 2; ++flip) {
    std::vector<std::array<Vec2, 3>> uv(m.num_faces());
    const Eigen::Matrix2d Rk = lattice_rotation(k).cast<double>();
    const Vec2 period(-m_around, 2 * m_around);
    for (int f = 0; f < m.num_faces(); ++f) {
      const double phi0 = sw[m.F[f][0]][1];
      for (int i = 0; i < 3; ++i) {
        const Vec2 si = sw[m.F[f][i]];
        const Vec2 P((flip ? -1 : 1) * s_z * si[0], per_unit * si[1]);
        Vec2 a = snap(plane_to_lattice(P) + offset);
        a += std::round((phi0 - si[1]) / (2 * kPi)) * period;
        uv[f][i] = Rk * a;
      }
    }
    ParamResult p = param_from_corners(m, t, uv);
    if (all_ccw(p)) return p;
  }
  throw std::runtime_error("cylinder_param: no orientation gives a CCW parametrization");
}

//! Height field (x, y, z(x, y)): lattice coords of Rot(angle)·(x, y)/h + offset.
inline ParamResult heightfield_param(const TriMesh& m, const TriTopology& t, double h, double angle,
                                     Vec2 offset = Vec2::Zero()) {
  return planar_param(m, t, h, angle, offset);
}

//! A +1/6 cone: five of the six 60° sectors of a triangulated lattice hexagon (scale s, N rows),
//! glued along the missing sector's sides and embedded as a cone with total angle 300°. The apex
//! sits on the lattice point 0; the seam carries the rotation R.
struct ConeMesh {
  TriMesh mesh;
  std::vector<std::array<Vec2, 3>> uv;
  int apex = -1;
};
inline ConeMesh make_cone(int N, double s) {
  ConeMesh c;
  s = snap(s);
  std::map<std::pair<long long, long long>, int> vid;
  auto lattice_point = [&](int k, int i, int j) {
    const Vec2i u = lattice_rotation(k) * Vec2i(1, 0), w = lattice_rotation(k + 1) * Vec2i(1, 0);
    return Vec2(s * (i * u[0] + j * w[0]), s * (i * u[1] + j * w[1]));
  };
  auto vertex = [&](int k, int i, int j) {
    if (k == 4 && i == 0) k = 0, i = j, j = 0;  // glue the last sector's far side to sector 0
    if (j == 0 && k > 0 && i > 0) { /* ray shared with sector k-1 */ }
    const Vec2 a = lattice_point(k, i, j);
    const auto key = std::make_pair(std::llround(a[0] * (1 << 24)), std::llround(a[1] * (1 << 24)));
    auto it = vid.find(key);
    if (it != vid.end()) return it->second;
    const Vec2 P(a[0] + 0.5 * a[1], std::sqrt(3.0) / 2 * a[1]);
    const double rho = P.norm();
    double alpha = std::atan2(P[1], P[0]);
    if (alpha < -1e-12) alpha += 2 * kPi;
    const double beta = alpha * 6.0 / 5.0;
    c.mesh.V.emplace_back(rho * 5.0 / 6.0 * std::cos(beta), rho * 5.0 / 6.0 * std::sin(beta),
                          -rho * std::sqrt(11.0) / 6.0);
    const int id = c.mesh.num_vertices() - 1;
    vid.emplace(key, id);
    return id;
  };
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < N; ++i)
      for (int j = 0; i + j < N; ++j) {
        const std::array<std::array<int, 2>, 3> up{{{i, j}, {i + 1, j}, {i, j + 1}}};
        const std::array<std::array<int, 2>, 3> dn{{{i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
        for (int t = 0; t < 2; ++t) {
          if (t == 1 && i + j + 2 > N) continue;
          const auto& T = t == 0 ? up : dn;
          std::array<int, 3> f;
          std::array<Vec2, 3> uv;
          for (int q = 0; q < 3; ++q) {
            f[q] = vertex(k, T[q][0], T[q][1]);
            uv[q] = lattice_point(k, T[q][0], T[q][1]);
          }
          c.mesh.F.push_back(f);
          c.uv.push_back(uv);
        }
      }
  c.apex = vertex(0, 0, 0);
  return c;
}

inline CurvatureResult uniform_curvature(const TriMesh& m, CurvatureClass cls) {
  CurvatureResult c;
  const int nf = m.num_faces();
  c.k_min.assign(nf, 0);
  c.k_max.assign(nf, 0);
  c.d_min.assign(nf, Vec3::UnitX());
  c.d_max.assign(nf, Vec3::UnitY());
  c.face_class.assign(nf, cls);
  c.highly_curved.assign(nf, 0);
  return c;
}

//! MetricResult with only the guide set: dir(centroid) projected to each face's plane.
template <class Fn>
MetricResult guide_metric(const TriMesh& m, Fn dir) {
  MetricResult g;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec3 c = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
    const Vec3 n = face_normal(m, f);
    Vec3 d = dir(c);
    d -= d.dot(n) * n;
    g.guide.push_back(d.normalized());
  }
  return g;
}

//! Polygon-mesh invariants: manifold edges and vertex fans, boundary loops, degrees.
struct PolyCheck {
  bool ok = true;
  std::string why;
  int boundary_loops = 0, euler = 0, interior_vertices = 0, interior_not_degree3 = 0;
  std::map<int, int> face_degree;  //!< degree → count over all faces
  std::vector<uint8_t> boundary_vertex;
};
inline PolyCheck check_polymesh(const PolyMesh& pm) {
  PolyCheck r;
  auto fail = [&](const std::string& w) {
    if (r.ok) r.why = w;
    r.ok = false;
  };
  const int nv = pm.num_vertices();
  auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  std::unordered_map<uint64_t, int> directed;
  std::vector<int> used(nv, 0);
  for (int f = 0; f < pm.num_faces(); ++f) {
    const auto& F = pm.F[f];
    r.face_degree[int(F.size())]++;
    if (F.size() < 3) fail("face " + std::to_string(f) + " has < 3 vertices");
    std::set<int> uniq(F.begin(), F.end());
    if (uniq.size() != F.size()) fail("face " + std::to_string(f) + " repeats a vertex");
    for (size_t i = 0; i < F.size(); ++i) {
      const int a = F[i], b = F[(i + 1) % F.size()];
      if (a < 0 || a >= nv) { fail("bad index"); continue; }
      used[a]++;
      if (!directed.emplace(key(a, b), f).second)
        fail("directed edge (" + std::to_string(a) + "," + std::to_string(b) + ") used twice");
    }
  }
  for (int v = 0; v < nv; ++v)
    if (!used[v]) fail("vertex " + std::to_string(v) + " unused");
  std::set<uint64_t> undirected;
  r.boundary_vertex.assign(nv, 0);
  std::unordered_map<int, int> bnext;
  for (const auto& [k, f] : directed) {
    const int a = int(k >> 32), b = int(k & 0xffffffffu);
    undirected.insert(key(std::min(a, b), std::max(a, b)));
    if (!directed.count(key(b, a))) {
      r.boundary_vertex[a] = r.boundary_vertex[b] = 1;
      if (!bnext.emplace(a, b).second) fail("vertex " + std::to_string(a) + " has two boundary edges out");
    }
  }
  // Boundary loops.
  std::set<int> seen;
  for (const auto& [a, b] : bnext) {
    if (seen.count(a)) continue;
    ++r.boundary_loops;
    int x = a;
    while (!seen.count(x)) {
      seen.insert(x);
      auto it = bnext.find(x);
      if (it == bnext.end()) { fail("open boundary chain"); break; }
      x = it->second;
    }
  }
  // Vertex fans: wedges (prev → next) around each vertex must chain into one fan.
  std::vector<std::vector<std::pair<int, int>>> wedges(nv);
  for (const auto& F : pm.F)
    for (size_t i = 0; i < F.size(); ++i)
      wedges[F[i]].push_back({F[(i + F.size() - 1) % F.size()], F[(i + 1) % F.size()]});
  std::vector<int> nbr_count(nv, 0);
  for (int v = 0; v < nv; ++v) {
    std::map<int, int> by_prev;  // wedge with given prev
    for (size_t w = 0; w < wedges[v].size(); ++w)
      if (!by_prev.emplace(wedges[v][w].first, int(w)).second) fail("vertex " + std::to_string(v) + " non-manifold");
    // Start at a wedge whose prev is not any wedge's next (boundary), else anywhere.
    std::set<int> nexts;
    for (auto& w : wedges[v]) nexts.insert(w.second);
    int start = 0;
    for (size_t w = 0; w < wedges[v].size(); ++w)
      if (!nexts.count(wedges[v][w].first)) start = int(w);
    int count = 0, w = start;
    std::set<int> visited;
    while (w >= 0 && !visited.count(w)) {
      visited.insert(w);
      ++count;
      auto it = by_prev.find(wedges[v][w].second);
      w = it == by_prev.end() ? -1 : it->second;
    }
    if (count != static_cast<int>(wedges[v].size())) fail("vertex " + std::to_string(v) + " has several fans");
    std::set<int> nb;
    for (auto& x : wedges[v]) nb.insert(x.first), nb.insert(x.second);
    nbr_count[v] = static_cast<int>(nb.size());
  }
  for (int v = 0; v < nv; ++v)
    if (!r.boundary_vertex[v]) {
      r.interior_vertices++;
      if (nbr_count[v] != 3) r.interior_not_degree3++;
    }
  r.euler = nv - static_cast<int>(undirected.size()) + pm.num_faces();
  return r;
}

//! Interior faces (no boundary vertex) by degree.
inline std::map<int, int> interior_face_degrees(const PolyMesh& pm, const PolyCheck& c) {
  std::map<int, int> d;
  for (const auto& F : pm.F) {
    bool inner = true;
    for (int v : F) inner &= !c.boundary_vertex[v];
    if (inner) d[int(F.size())]++;
  }
  return d;
}

}  // namespace dupin::testutil
