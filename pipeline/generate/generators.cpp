// Test and demo meshes with known parametrisations; see generators.h.
#include "generate/generators.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <tuple>

#include "core/errors.h"

namespace dupin {
namespace {

constexpr double kPi = std::numbers::pi;

// A row of vertices with a parameter along the row (x for grids, angle for rings), used by the
// strip "zip" below.
struct Row {
  std::vector<int> idx;
  std::vector<double> s;
};

// Triangulates the strip between a lower row L and an upper row U whose parameters both run from
// the same start to the same end, always advancing the row whose next vertex comes first: this
// gives near-equilateral triangles for offset lattices and handles rows of different length.
// Orientation: (parameter, lower→upper) is assumed to be counter-clockwise seen from outside.
// For periodic rows, the row is closed by wrapping to its first vertex at s + period.
void zip_rows(const Row& L, const Row& U, bool periodic, double period,
              std::vector<std::array<int, 3>>& F) {
  const int m = static_cast<int>(L.idx.size()), M = static_cast<int>(U.idx.size());
  const int ma = periodic ? m : m - 1, Mb = periodic ? M : M - 1;
  auto sl = [&](int a) { return a < m ? L.s[a] : L.s[a - m] + period; };
  auto su = [&](int b) { return b < M ? U.s[b] : U.s[b - M] + period; };
  auto il = [&](int a) { return L.idx[a % m]; };
  auto iu = [&](int b) { return U.idx[b % M]; };
  int a = 0, b = 0;
  while (a < ma || b < Mb) {
    bool advance_lower = b == Mb || (a < ma && sl(a + 1) <= su(b + 1));
    if (advance_lower) {
      F.push_back({il(a), il(a + 1), iu(b)});
      ++a;
    } else {
      F.push_back({il(a), iu(b + 1), iu(b)});
      ++b;
    }
  }
}

// Triangular lattice on [-w, w]² (rows along y, odd rows shifted by half a cell and clamped at
// the ends), lifted by the height function; n cells along x, round(n·2/√3) rows.
TriMesh height_field(double w, int n, const std::function<double(double, double)>& z) {
  n = std::max(n, 1);
  const int ny = std::max(1, static_cast<int>(std::lround(n * 2.0 / std::sqrt(3.0))));
  const double h = 2.0 * w / n;
  TriMesh m;
  std::vector<Row> rows(ny + 1);
  for (int j = 0; j <= ny; ++j) {
    const double y = -w + 2.0 * w * j / ny;
    std::vector<double> xs;
    if (j % 2 == 0) {
      for (int i = 0; i <= n; ++i) xs.push_back(-w + i * h);
    } else {
      xs.push_back(-w);
      for (int i = 0; i < n; ++i) xs.push_back(-w + (i + 0.5) * h);
      xs.push_back(w);
    }
    xs.back() = w;  // exact boundary coordinate
    for (double x : xs) {
      rows[j].idx.push_back(m.num_vertices());
      rows[j].s.push_back(x);
      m.V.emplace_back(x, y, z(x, y));
    }
  }
  for (int j = 0; j < ny; ++j) zip_rows(rows[j], rows[j + 1], false, 0, m.F);
  return m;
}

// Rings around a periodic direction: ring j has n vertices at angle 2π(i + s_j)/n with s_j
// alternating 0 and ½, so consecutive rings interlock into a valence-6 lattice.
void zip_ring_strips(const std::vector<Row>& rings, bool periodic_rings, std::vector<std::array<int, 3>>& F) {
  const int nr = static_cast<int>(rings.size());
  const int strips = periodic_rings ? nr : nr - 1;
  for (int j = 0; j < strips; ++j) zip_rows(rings[j], rings[(j + 1) % nr], true, 2 * kPi, F);
}

// Disk of radius 1 in concentric rings, ring k (k = 1..n) with 6k vertices, every ring starting at
// angle 0: the hexagonal lattice bent onto circles (valence 6 almost everywhere). Returns the
// (ρ, α) of each vertex and the triangles, CCW in the (x, y) = ρ(cos α, sin α) plane.
void polar_disk(int n, std::vector<Vec2>& polar, std::vector<std::array<int, 3>>& F) {
  polar.clear();
  polar.emplace_back(0.0, 0.0);
  std::vector<Row> rings(n + 1);
  rings[0].idx = {0};
  rings[0].s = {0.0};
  for (int k = 1; k <= n; ++k)
    for (int i = 0; i < 6 * k; ++i) {
      rings[k].idx.push_back(static_cast<int>(polar.size()));
      rings[k].s.push_back(2 * kPi * i / (6 * k));
      polar.emplace_back(double(k) / n, 2 * kPi * i / (6 * k));
    }
  for (int i = 0; i < 6; ++i) F.push_back({0, rings[1].idx[i], rings[1].idx[(i + 1) % 6]});
  // Outer ring is the "lower" row: (α, −ρ) is counter-clockwise in the plane.
  for (int k = 2; k <= n; ++k) zip_rows(rings[k], rings[k - 1], true, 2 * kPi, F);
}

// Welds exactly equal positions (used after mirroring, where shared vertices are bit-identical).
TriMesh weld_exact(const TriMesh& in) {
  std::map<std::tuple<double, double, double>, int> id;
  std::vector<int> remap(in.V.size());
  TriMesh out;
  for (size_t v = 0; v < in.V.size(); ++v) {
    Vec3 p = in.V[v];
    for (int c = 0; c < 3; ++c)
      if (p[c] == 0.0) p[c] = 0.0;  // -0 → +0
    auto [it, inserted] = id.emplace(std::make_tuple(p.x(), p.y(), p.z()), out.num_vertices());
    if (inserted) out.V.push_back(p);
    remap[v] = it->second;
  }
  for (const auto& f : in.F) out.F.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
  return out;
}

// One level of Loop subdivision (Warren's β inside; on the boundary the cubic B-spline rule of
// the boundary polyline, so open surfaces keep smooth, un-shrunk rims).
TriMesh loop_subdivide_once(const TriMesh& m) {
  const TriTopology t = build_topology(m);
  const int nv = m.num_vertices();
  TriMesh out;
  out.V.resize(nv + t.num_edges());
  for (int v = 0; v < nv; ++v) {
    auto hs = outgoing_halfedges(m, t, v);
    if (hs.empty()) {
      out.V[v] = m.V[v];
      continue;
    }
    if (t.is_boundary_vertex[v]) {
      const Vec3& next = m.V[head_vertex(m, hs.front())];
      const Vec3& prev = m.V[tail_vertex(m, prev_halfedge(hs.back()))];
      out.V[v] = 0.75 * m.V[v] + 0.125 * (next + prev);
      continue;
    }
    const int k = static_cast<int>(hs.size());
    const double beta = k == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * k);
    Vec3 sum = Vec3::Zero();
    for (int h : hs) sum += m.V[head_vertex(m, h)];
    out.V[v] = (1.0 - k * beta) * m.V[v] + beta * sum;
  }
  for (int e = 0; e < t.num_edges(); ++e) {
    const int h = t.edge_halfedges[e][0], o = t.edge_halfedges[e][1];
    const Vec3& a = m.V[tail_vertex(m, h)];
    const Vec3& b = m.V[head_vertex(m, h)];
    if (o < 0) {
      out.V[nv + e] = 0.5 * (a + b);
      continue;
    }
    const Vec3& c = m.V[m.F[h / 3][(h % 3 + 2) % 3]];
    const Vec3& d = m.V[m.F[o / 3][(o % 3 + 2) % 3]];
    out.V[nv + e] = 0.375 * (a + b) + 0.125 * (c + d);
  }
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto& F = m.F[f];
    const int e0 = nv + t.edge_of[3 * f], e1 = nv + t.edge_of[3 * f + 1], e2 = nv + t.edge_of[3 * f + 2];
    out.F.push_back({F[0], e0, e2});
    out.F.push_back({F[1], e1, e0});
    out.F.push_back({F[2], e2, e1});
    out.F.push_back({e0, e1, e2});
  }
  return out;
}

// Geodesic icosphere of frequency k on the unit sphere: every icosahedron face split into k²
// triangles, then projected. Vertices are keyed by their barycentric weights on the icosahedron
// corners, so edge and corner vertices are shared exactly.
TriMesh unit_icosphere(int k) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Vec3> C = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                               {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  const int T[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  TriMesh m;
  std::map<std::array<int, 6>, int> id;
  for (const auto& tri : T) {
    auto vertex = [&](int i, int j) {
      std::array<std::pair<int, int>, 3> w = {{{tri[0], k - i - j}, {tri[1], i}, {tri[2], j}}};
      std::sort(w.begin(), w.end());
      std::array<int, 6> key{};
      int n = 0;
      for (auto [c, wt] : w)
        if (wt > 0) key[n++] = c, key[n++] = wt;
      for (; n < 6; ++n) key[n] = -1;
      auto [it, inserted] = id.emplace(key, m.num_vertices());
      if (inserted) {
        Vec3 p = (C[tri[0]] * (k - i - j) + C[tri[1]] * i + C[tri[2]] * j) / k;
        m.V.push_back(p.normalized());
      }
      return it->second;
    };
    for (int j = 0; j < k; ++j)
      for (int i = 0; i + j < k; ++i) {
        m.F.push_back({vertex(i, j), vertex(i + 1, j), vertex(i, j + 1)});
        if (i + j + 2 <= k) m.F.push_back({vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1)});
      }
  }
  return m;
}

int sphere_frequency(int resolution) { return std::max(1, resolution / 4); }

}  // namespace

TriMesh make_sphere(double r, int resolution) {
  TriMesh m = unit_icosphere(sphere_frequency(resolution));
  for (auto& p : m.V) p *= r;
  return m;
}

TriMesh make_ellipsoid(double a, double b, double c, int resolution) {
  TriMesh m = unit_icosphere(sphere_frequency(resolution));
  for (auto& p : m.V) p = Vec3(a * p.x(), b * p.y(), c * p.z());
  return m;
}

TriMesh make_torus(double R, double r, int n_major, int n_minor) {
  n_major = std::max(n_major, 3);
  n_minor = std::max(n_minor, 4);
  n_minor += n_minor % 2;  // the alternating half-step ring offset must close up around θ
  TriMesh m;
  std::vector<Row> rings(n_minor);
  for (int j = 0; j < n_minor; ++j) {
    const double theta = 2 * kPi * j / n_minor, shift = 0.5 * (j % 2);
    for (int i = 0; i < n_major; ++i) {
      const double phi = 2 * kPi * (i + shift) / n_major;
      rings[j].idx.push_back(m.num_vertices());
      rings[j].s.push_back(phi);
      m.V.emplace_back((R + r * std::cos(theta)) * std::cos(phi), (R + r * std::cos(theta)) * std::sin(phi),
                       r * std::sin(theta));
    }
  }
  zip_ring_strips(rings, true, m.F);
  return m;
}

namespace {

// The open cylinder's rings into `m`, zipped; returns the rings (bottom first) for the caps.
std::vector<Row> add_cylinder_side(TriMesh& m, double r, double height, int n_around, int n_along) {
  n_around = std::max(n_around, 3);
  n_along = std::max(n_along, 1);
  std::vector<Row> rings(n_along + 1);
  for (int j = 0; j <= n_along; ++j) {
    const double z = -0.5 * height + height * j / n_along, shift = 0.5 * (j % 2);
    for (int i = 0; i < n_around; ++i) {
      const double phi = 2 * kPi * (i + shift) / n_around;
      rings[j].idx.push_back(m.num_vertices());
      rings[j].s.push_back(phi);
      m.V.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  zip_ring_strips(rings, false, m.F);
  return rings;
}

}  // namespace

TriMesh make_cylinder(double r, double height, int n_around, int n_along) {
  TriMesh m;
  add_cylinder_side(m, r, height, n_around, n_along);
  return m;
}

namespace {

// A flat cap of radius r at height z closing `rim` (a ring of the side, its vertices at radius r):
// rings k = 1..n_rings−1 of radius r·k/n_rings with about |rim|·k/n_rings vertices each, zipped
// inward to a centre vertex. CCW seen from +z when `up`, else from −z.
void add_cap(TriMesh& m, const Row& rim, double r, double z, int n_rings, bool up) {
  std::vector<Row> rings(n_rings + 1);
  rings[n_rings] = rim;
  const int n = static_cast<int>(rim.idx.size());
  for (int k = 1; k < n_rings; ++k) {
    const int count = std::max(3, static_cast<int>(std::lround(double(n) * k / n_rings)));
    for (int i = 0; i < count; ++i) {
      const double phi = 2 * kPi * (i + 0.5 * (k % 2)) / count;
      rings[k].idx.push_back(m.num_vertices());
      rings[k].s.push_back(phi);
      m.V.emplace_back(r * k / n_rings * std::cos(phi), r * k / n_rings * std::sin(phi), z);
    }
  }
  const int centre = m.num_vertices();
  m.V.emplace_back(0.0, 0.0, z);
  std::vector<std::array<int, 3>> F;
  const Row& first = rings[1];
  const size_t n1 = first.idx.size();
  for (size_t i = 0; i < n1; ++i) F.push_back({centre, first.idx[i], first.idx[(i + 1) % n1]});
  // The outer ring is the "lower" row, as in polar_disk: CCW seen from +z.
  for (int k = 2; k <= n_rings; ++k) zip_rows(rings[k], rings[k - 1], true, 2 * kPi, F);
  for (auto& t : F) {
    if (!up) std::swap(t[1], t[2]);
    m.F.push_back(t);
  }
}

}  // namespace

TriMesh make_capped_cylinder(double r, double height, int n_around, int n_along, int n_rings) {
  n_rings = std::max(n_rings, 1);
  TriMesh m;
  const std::vector<Row> rings = add_cylinder_side(m, r, height, n_around, n_along);
  // The caps share the side's end rings: watertight without welding.
  add_cap(m, rings.front(), r, -0.5 * height, n_rings, false);
  add_cap(m, rings.back(), r, 0.5 * height, n_rings, true);
  return m;
}

TriMesh make_hyperbolic_paraboloid(double w, int n) {
  return height_field(w, n, [](double x, double y) { return x * y; });
}

TriMesh make_monkey_saddle(double w, int n) {
  return height_field(w, n, [](double x, double y) { return x * x * x - 3 * x * y * y; });
}

TriMesh make_roof(double w, int n) {
  return height_field(w, n, [w](double x, double y) {
    return 0.25 * w * (std::cos(kPi * x / w) + std::cos(kPi * y / w));
  });
}

TriMesh make_canopy(double w, int n) {
  std::vector<Vec2> polar;
  TriMesh m;
  const int rings = std::max(1, n / 2);
  polar_disk(rings, polar, m.F);
  for (const auto& pa : polar) {
    const double s = pa[0], a = pa[1];
    m.V.emplace_back(w * s * std::cos(a), w * s * std::sin(a),
                     w * (0.3 * (1 - s * s) + 0.1 * std::pow(s, 5) * std::cos(5 * a)));
  }
  return m;
}

TriMesh make_disk(double r, int n) {
  std::vector<Vec2> polar;
  TriMesh m;
  polar_disk(std::max(1, n / 2), polar, m.F);
  for (const auto& pa : polar) m.V.emplace_back(r * pa[0] * std::cos(pa[1]), r * pa[0] * std::sin(pa[1]), 0.0);
  return m;
}

TriMesh make_annulus(double r_inner, double r_outer, int n) {
  // The polar disk's rings from the one nearest r_inner / r_outer outward, renumbered.
  const int rings = std::max(2, n / 2);
  const int first = std::clamp(int(std::lround(rings * r_inner / r_outer)), 1, rings - 1);
  std::vector<Vec2> polar;
  std::vector<std::array<int, 3>> F;
  polar_disk(rings, polar, F);
  const double s0 = double(first) / rings - 1e-12;
  TriMesh m;
  std::vector<int> id(polar.size(), -1);
  for (const auto& f : F) {
    if (polar[f[0]][0] < s0 || polar[f[1]][0] < s0 || polar[f[2]][0] < s0) continue;
    std::array<int, 3> g;
    for (int i = 0; i < 3; ++i) {
      if (id[f[i]] < 0) {
        id[f[i]] = m.num_vertices();
        const Vec2& pa = polar[f[i]];
        m.V.emplace_back(r_outer * pa[0] * std::cos(pa[1]), r_outer * pa[0] * std::sin(pa[1]), 0.0);
      }
      g[i] = id[f[i]];
    }
    m.F.push_back(g);
  }
  return m;
}

TriMesh make_dome(double r, int n, double half_angle_deg) {
  std::vector<Vec2> polar;
  TriMesh m;
  polar_disk(std::max(1, n / 2), polar, m.F);
  const double theta0 = half_angle_deg * kPi / 180;
  for (const auto& pa : polar) {
    const double th = pa[0] * theta0;
    m.V.emplace_back(r * std::sin(th) * std::cos(pa[1]), r * std::sin(th) * std::sin(pa[1]),
                     r * (std::cos(th) - std::cos(theta0)));
  }
  return m;
}

TriMesh make_schwarz_p(int n) {
  // Octant patch in [0, π]³: along d = (1,1,1)/√3 the function f = Σ cos x_i strictly decreases
  // inside the cube (∂f/∂d = −Σ sin x_i / √3 < 0), so the patch is a graph over the plane ⟂ d.
  // Its projection is star-shaped around c = (π/2)(1,1,1) with the six corners of the boundary
  // hexagon at polar angles 0°, 60°, ... in the basis (e1, e2) below; a polar disk with rings
  // scaled to the boundary radius at each angle maps onto it.
  const int rings = std::max(2, n / 4);
  const Vec3 d = Vec3(1, 1, 1).normalized(), e1 = Vec3(1, -1, 0).normalized(), e2 = d.cross(e1);
  const Vec3 c = Vec3::Constant(kPi / 2);
  auto f = [](const Vec3& p) { return std::cos(p.x()) + std::cos(p.y()) + std::cos(p.z()); };
  // Segment of the line q + t·d inside the cube; returns false if it misses the cube.
  auto segment = [&](const Vec3& q, double& t0, double& t1) {
    t0 = -1e300, t1 = 1e300;
    for (int i = 0; i < 3; ++i) {
      t0 = std::max(t0, (0.0 - q[i]) / d[i]);
      t1 = std::min(t1, (kPi - q[i]) / d[i]);
    }
    return t0 <= t1;
  };
  auto has_root = [&](const Vec3& q) {
    double t0, t1;
    return segment(q, t0, t1) && f(q + t0 * d) >= 0 && f(q + t1 * d) <= 0;
  };
  auto lift = [&](const Vec3& q) {
    double t0, t1;
    segment(q, t0, t1);
    for (int it = 0; it < 200 && t1 - t0 > 1e-15; ++it) {
      double tm = 0.5 * (t0 + t1);
      (f(q + tm * d) > 0 ? t0 : t1) = tm;
    }
    Vec3 p = q + 0.5 * (t0 + t1) * d;
    for (int i = 0; i < 3; ++i) {  // boundary points onto the cube faces exactly, for mirroring
      if (std::abs(p[i]) < 1e-9) p[i] = 0.0;
      if (std::abs(p[i] - kPi) < 1e-9) p[i] = kPi;
    }
    return p;
  };
  auto boundary_radius = [&](const Vec3& u) {
    double lo = 0, hi = 2 * kPi;
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      double mid = 0.5 * (lo + hi);
      (has_root(c + mid * u) ? lo : hi) = mid;
    }
    return lo;
  };
  std::vector<Vec2> polar;
  TriMesh octant;
  polar_disk(rings, polar, octant.F);
  std::map<double, double> radius_at;
  for (const auto& pa : polar) {
    const Vec3 u = std::cos(pa[1]) * e1 + std::sin(pa[1]) * e2;
    auto it = radius_at.find(pa[1]);
    if (it == radius_at.end()) it = radius_at.emplace(pa[1], boundary_radius(u)).first;
    octant.V.push_back(lift(c + pa[0] * it->second * u));
  }
  // Polar disk is CCW seen from +d, i.e. along −∇f = (sin x, sin y, sin z): that is the normal.
  TriMesh all;
  for (int s = 0; s < 8; ++s) {
    const Vec3 sign((s & 1) ? -1 : 1, (s & 2) ? -1 : 1, (s & 4) ? -1 : 1);
    const int base = all.num_vertices();
    for (const auto& p : octant.V) all.V.push_back(p.cwiseProduct(sign));
    const bool flip = sign.prod() < 0;
    for (const auto& t : octant.F) {
      if (flip)
        all.F.push_back({base + t[0], base + t[2], base + t[1]});
      else
        all.F.push_back({base + t[0], base + t[1], base + t[2]});
    }
  }
  return weld_exact(all);
}

TriMesh make_genus2(int resolution) {
  // Hull of a 5×3×1 block of unit voxels with the voxels (1,1) and (3,1) removed (a two-hole
  // slab, genus 2), triangulated and Loop-subdivided; centred at the origin.
  const int NX = 5, NY = 3, NZ = 1;
  auto solid = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= NX || j >= NY || k >= NZ) return false;
    return !(j == 1 && (i == 1 || i == 3));
  };
  TriMesh m;
  std::map<std::array<int, 3>, int> id;
  auto vid = [&](int i, int j, int k) {
    auto [it, inserted] = id.emplace(std::array<int, 3>{i, j, k}, m.num_vertices());
    if (inserted) m.V.emplace_back(i - 0.5 * NX, j - 0.5 * NY, k - 0.5 * NZ);
    return it->second;
  };
  for (int i = 0; i < NX; ++i)
    for (int j = 0; j < NY; ++j)
      for (int k = 0; k < NZ; ++k) {
        if (!solid(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> nb = {i, j, k};
            nb[axis] += side ? 1 : -1;
            if (solid(nb[0], nb[1], nb[2])) continue;
            // Face in the plane axis = const; (u, v) are the other two axes in cyclic order, so
            // (u, v, axis) is right-handed and the quad (0,0),(1,0),(1,1),(0,1) faces +axis.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::array<int, 3> o = {i, j, k};
            o[axis] += side;
            auto corner = [&](int du, int dv) {
              std::array<int, 3> p = o;
              p[u] += du;
              p[v] += dv;
              return vid(p[0], p[1], p[2]);
            };
            int q[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
            if (!side) std::swap(q[1], q[3]);
            m.F.push_back({q[0], q[1], q[2]});
            m.F.push_back({q[0], q[2], q[3]});
          }
      }
  const int levels = std::clamp(static_cast<int>(std::lround(std::log2(std::max(resolution, 4) / 4.0))), 1, 6);
  m = loop_subdivide(m, levels);
  // Loop keeps flat control regions flat (the slab's top, bottom and straight walls); bending by
  // the volume-preserving shear z += 0.1·(x² + y²) curves them so no region has K ≡ 0.
  for (auto& p : m.V) p.z() += 0.1 * (p.x() * p.x() + p.y() * p.y());
  return m;
}

namespace {

// A square grid over the integer rectangle [0, nu]×[0, nv] lifted by `at(i, j)`, each cell split
// along its (0,0)–(1,1) diagonal, or the other one where `anti(i, j)`; `flip` reverses the
// orientation.
void add_grid(int nu, int nv, const std::function<Vec3(int, int)>& at, bool flip, TriMesh& m,
              const std::function<bool(int, int)>& anti = {}) {
  const int base = m.num_vertices();
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) m.V.push_back(at(i, j));
  auto id = [&](int i, int j) { return base + j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      std::array<int, 3> t1{id(i, j), id(i + 1, j), id(i + 1, j + 1)}, t2{id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      if (anti && anti(i, j)) t1 = {id(i, j), id(i + 1, j), id(i, j + 1)}, t2 = {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      if (flip) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
      m.F.push_back(t1);
      m.F.push_back(t2);
    }
}

}  // namespace

TriMesh make_folded_plate(double w, int n, double angle_deg) {
  n = std::max(2, n + (n & 1));  // even: the crease x = 0 is a grid line
  const double h = 2 * w / n, slope = std::tan(angle_deg * kPi / 360.0);
  TriMesh m;
  add_grid(n, n, [&](int i, int j) {
    const double x = -w + i * h, y = -w + j * h;
    return Vec3(x, y, slope * std::abs(x) + 0.15 * y * y / w);
  }, false, m);
  return m;
}

TriMesh make_plate(double a, double b, int n) {
  const int nb = std::max(1, int(std::lround(n * b / a)));
  TriMesh m;
  add_grid(n, nb, [&](int i, int j) { return Vec3(-a / 2 + a * i / n, -b / 2 + b * j / nb, 0); }, false, m);
  return m;
}

TriMesh make_box(double a, double b, double c, int n, bool open) {
  const double h = std::min({a, b, c}) / std::max(1, n);
  const int na = std::max(1, int(std::lround(a / h))), nb = std::max(1, int(std::lround(b / h))),
            nc = std::max(1, int(std::lround(c / h)));
  const double ha = a / na, hb = b / nb, hc = c / nc;
  TriMesh m;
  // Each side from integer grid coordinates, so shared edges agree bit for bit (welded below).
  auto P = [&](int i, int j, int k) { return Vec3(i * ha, j * hb, k * hc); };
  add_grid(na, nb, [&](int i, int j) { return P(i, j, 0); }, true, m);    // bottom, −z
  if (!open) add_grid(na, nb, [&](int i, int j) { return P(i, j, nc); }, false, m);  // top, +z
  add_grid(na, nc, [&](int i, int k) { return P(i, 0, k); }, false, m);   // front, −y
  add_grid(na, nc, [&](int i, int k) { return P(i, nb, k); }, true, m);   // back, +y
  add_grid(nb, nc, [&](int j, int k) { return P(0, j, k); }, true, m);    // left, −x
  add_grid(nb, nc, [&](int j, int k) { return P(na, j, k); }, false, m);  // right, +x
  return weld_exact(m);
}

TriMesh make_l_roof(double w, int n) {
  n = std::max(2, n + (n & 1));  // even: the ridges x, y = w/2 are grid lines
  const double h = w / n;
  // Wing A along x (ridge y = w/2), wing B along y (ridge x = w/2); over the square where they
  // meet the higher roof wins: valleys on the diagonals through the ridges' crossing.
  auto z = [&](double x, double y) {
    const double za = 0.5 * (w / 2 - std::abs(y - w / 2)), zb = 0.5 * (w / 2 - std::abs(x - w / 2));
    if (x <= w && y <= w) return std::max(za, zb);
    return x <= w ? zb : za;
  };
  TriMesh m;
  // The L as three squares of n×n cells, from integer grid coordinates (welded exactly); in the
  // corner square the cells are split along the valleys' directions.
  const int half = n / 2;
  for (auto [i0, j0] : {std::pair{0, 0}, std::pair{n, 0}, std::pair{0, n}}) {
    auto at = [&, i0 = i0, j0 = j0](int i, int j) {
      const double x = (i0 + i) * h, y = (j0 + j) * h;
      return Vec3(x, y, z(x, y));
    };
    auto anti = [&, i0 = i0, j0 = j0](int i, int j) { return i0 == 0 && j0 == 0 && ((i < half) != (j < half)); };
    add_grid(n, n, at, false, m, anti);
  }
  return weld_exact(m);
}

std::vector<std::string> generator_names() {
  return {"sphere", "ellipsoid", "torus", "cylinder", "capped_cylinder", "hyperbolic_paraboloid", "monkey_saddle",
          "roof", "schwarz_p", "canopy", "genus2", "folded_plate", "box", "cube", "l_roof", "disk", "annulus", "dome",
          "plate"};
}

TriMesh generate_shape(const std::string& name, const GeneratorOptions& o) {
  if (o.resolution < 1) throw InvalidInput("generate: resolution must be >= 1", "resolution");
  if (o.resolution > 4096) throw InvalidInput("generate: resolution must be <= 4096", "resolution");
  auto positive = [](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v))
      throw InvalidInput(std::string("generate: ") + field + " must be a positive number", field);
  };
  positive(o.radius, "radius");
  positive(o.major_radius, "major_radius");
  positive(o.height, "height");
  positive(o.scale, "scale");
  if (name == "torus" && !(o.radius < o.major_radius))
    throw InvalidInput("generate: torus needs radius < major_radius (else it self-intersects)", "radius");
  const int n = o.resolution;
  // Rows of an interlocked ring lattice are equilateral when their spacing is √3/2 of the step.
  const double row = std::sqrt(3.0) / 2.0;
  if (name == "sphere") return make_sphere(o.radius, n);
  if (name == "ellipsoid") return make_ellipsoid(o.radius, 0.8 * o.radius, 0.6 * o.radius, n);
  if (name == "torus") {
    const int minor = static_cast<int>(std::lround(n * o.radius / o.major_radius / row));
    return make_torus(o.major_radius, o.radius, n, minor);
  }
  if (name == "cylinder") {
    const double step = 2 * kPi * o.radius / n;
    return make_cylinder(o.radius, o.height, n, static_cast<int>(std::lround(o.height / (row * step))));
  }
  if (name == "capped_cylinder") {
    const double step = 2 * kPi * o.radius / n;
    return make_capped_cylinder(o.radius, o.height, n, static_cast<int>(std::lround(o.height / (row * step))),
                                static_cast<int>(std::lround(o.radius / (row * step))));
  }
  if (name == "hyperbolic_paraboloid") return make_hyperbolic_paraboloid(o.scale, n);
  if (name == "monkey_saddle") return make_monkey_saddle(o.scale, n);
  if (name == "roof") return make_roof(o.scale, n);
  if (name == "schwarz_p") return make_schwarz_p(n);
  if (name == "canopy") return make_canopy(o.scale, n);
  if (name == "genus2") return make_genus2(n);
  if (name == "folded_plate") {
    if (!(o.angle > 0 && o.angle < 180)) throw InvalidInput("generate: angle must be in (0, 180) degrees", "angle");
    return make_folded_plate(o.scale, n, o.angle);
  }
  if (name == "box") return make_box(2 * o.scale, o.scale, o.scale, n, true);
  if (name == "cube") return make_box(o.scale, o.scale, o.scale, n, false);
  if (name == "l_roof") return make_l_roof(o.scale, n);
  if (name == "disk") return make_disk(o.radius, n);
  if (name == "annulus") return make_annulus(0.5 * o.radius, o.radius, n);
  if (name == "plate") return make_plate(2 * o.scale, o.scale, n);
  if (name == "dome") {
    if (!(o.angle > 0 && o.angle <= 90)) throw InvalidInput("generate: dome angle must be in (0, 90] degrees", "angle");
    return make_dome(o.radius, n, o.angle);
  }
  std::string known;
  for (const auto& s : generator_names()) known += (known.empty() ? "" : ", ") + s;
  throw InvalidInput("generate: unknown shape '" + name + "' (known: " + known + ")", "shape");
}

TriMesh loop_subdivide(const TriMesh& m, int levels) {
  if (levels < 0 || levels > 8) throw InvalidInput("generate: subdivision levels must be in [0, 8]", "levels");
  TriMesh out = m;
  for (int l = 0; l < levels; ++l) out = loop_subdivide_once(out);
  return out;
}

}  // namespace dupin
