// Test inputs for planarization (stage 8): centroid duals of triangulated surfaces (non-planar
// hexagons on curved surfaces), noise, and brute-force distances that do not share code with the
// stage under test.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "generate/generators.h"

namespace dupin::planarize_test {

// Parameter grid with one diagonal per cell (interior valence 6), for the concave saddle below.
inline TriMesh grid_mesh(int nu, int nv, bool wrap_u, bool wrap_v,
                         const std::function<Vec3(double, double)>& f) {
  TriMesh m;
  const int cu = wrap_u ? nu : nu + 1, cv = wrap_v ? nv : nv + 1;
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) m.V.push_back(f(double(i) / nu, double(j) / nv));
  auto id = [&](int i, int j) { return (j % cv) * cu + (i % cu); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.F.push_back({a, b, c});
      m.F.push_back({a, c, d});
    }
  return m;
}

//! Maps a mesh to unit bbox diagonal centred at the origin (the stage's working units).
inline void normalize(TriMesh& m) {
  auto n = compute_normalization(m.V);
  for (auto& v : m.V) v = n.to_unit(v);
}

//! Centroid dual: one face per input vertex, made of the centroids of its incident triangles
//! in CCW order; at a boundary vertex the face also takes the midpoints of its two boundary
//! edges, so the dual's boundary vertices lie on the input boundary polyline.
inline PolyMesh centroid_dual(const TriMesh& m) {
  const TriTopology t = build_topology(m);
  PolyMesh d;
  for (int f = 0; f < m.num_faces(); ++f)
    d.V.push_back((m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0);
  std::vector<int> edge_mid(t.num_edges(), -1);
  auto mid = [&](int h) {
    int e = t.edge_of[h];
    if (edge_mid[e] < 0) {
      d.V.push_back(0.5 * (m.V[tail_vertex(m, h)] + m.V[head_vertex(m, h)]));
      edge_mid[e] = d.num_vertices() - 1;
    }
    return edge_mid[e];
  };
  for (int v = 0; v < m.num_vertices(); ++v) {
    auto hs = outgoing_halfedges(m, t, v);
    if (hs.empty()) continue;
    std::vector<int> face;
    if (t.is_boundary_vertex[v]) face.push_back(mid(hs.front()));
    for (int h : hs) face.push_back(face_of(h));
    if (t.is_boundary_vertex[v]) face.push_back(mid(prev_halfedge(hs.back())));
    if (face.size() >= 3) d.F.push_back(std::move(face));
  }
  return d;
}

//! Adds uniform noise of amplitude `amount` × mean edge length to every vertex (seeded).
inline void add_noise(PolyMesh& p, double amount, unsigned seed = 7) {
  double len = 0;
  int count = 0;
  for (const auto& f : p.F)
    for (size_t i = 0; i < f.size(); ++i, ++count) len += (p.V[f[i]] - p.V[f[(i + 1) % f.size()]]).norm();
  len /= std::max(count, 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& v : p.V) v += amount * len * Vec3(u(rng), u(rng), u(rng));
}

struct Shape {
  std::string name;
  TriMesh reference;  //!< normalised
  PolyMesh dual;      //!< noisy centroid dual
};

//! Open cylinder from a (φ, z) grid with one diagonal per cell. Its centroid dual has skewed
//! hexagons that can be made planar near the surface. (generate's cylinder has equilateral rows,
//! whose dual hexagons have two axial edges; those cannot be planar near a cylinder unless they
//! are reshaped to "bricks", which is the reshaping stage's job, so they make a test of the
//! distance guard instead.)
inline TriMesh skewed_cylinder(double r, double height, int n_around, int n_along) {
  return grid_mesh(n_around, n_along, true, false, [&](double u, double v) {
    return Vec3(r * std::cos(2 * std::numbers::pi * u), r * std::sin(2 * std::numbers::pi * u), height * (v - 0.5));
  });
}

//! Hyperbolic paraboloid z = x·y carrying the *concave* hexagons the reshaping stage makes in
//! hyperbolic regions (docs/method.md "Reshaping", δ = ½): the centroid dual of an equilateral
//! triangle grid, each vertex moved by R/2 away from its partner across the grid's "horizontal"
//! edges, the grid turned so those hexagons' hyperbola y'² − x'² = R²/4 becomes x·y = const. The
//! lifted interior hexagons are then exactly planar. (Convex hexagons cannot be planar on a
//! saddle, so the plain centroid dual is no fair test there.)
inline std::pair<TriMesh, PolyMesh> concave_hyperbolic_paraboloid(int n) {
  const double e = 2.0 / n, c = std::sqrt(0.5);
  auto flat = [&](double u, double v) {
    // Equilateral triangle grid, basis (1, 0) and (−½, √3/2), turned by −45°, centred.
    double a = e * n * (u - 0.5), b = e * n * (v - 0.5);
    double x = a - 0.5 * b, y = std::sqrt(3.0) / 2 * b;
    return Vec3(c * (x + y), c * (y - x), 0.0);
  };
  TriMesh m = grid_mesh(n, n, false, false, flat);
  PolyMesh d = centroid_dual(m);
  const double R = e / std::sqrt(3.0);
  const Vec3 horizontal = Vec3(c, -c, 0);  // the grid's u direction after the turn
  std::vector<Vec3> moved = d.V;
  const TriTopology t = build_topology(m);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      int h = 3 * f + i;
      Vec3 dir = m.V[head_vertex(m, h)] - m.V[tail_vertex(m, h)];
      if (std::abs(dir.normalized().dot(horizontal)) < 0.99) continue;
      // Partner: the centroid across this edge, or the edge midpoint on the boundary.
      Vec3 partner = t.opposite[h] >= 0 ? d.V[face_of(t.opposite[h])]
                                        : 0.5 * (m.V[head_vertex(m, h)] + m.V[tail_vertex(m, h)]);
      moved[f] = d.V[f] + 0.5 * R * (d.V[f] - partner).normalized();
    }
  d.V = moved;
  auto lift = [](Vec3& p) { p.z() = p.x() * p.y(); };
  for (auto& p : m.V) lift(p);
  for (auto& p : d.V) lift(p);
  return {m, d};
}

//! Maps reference and dual by the reference's normalisation (the stage's working units).
inline void normalize(TriMesh& m, PolyMesh& d) {
  auto n = compute_normalization(m.V);
  for (auto& v : m.V) v = n.to_unit(v);
  for (auto& v : d.V) v = n.to_unit(v);
}

//! The four test shapes at a size that keeps the test fast (~1–3k triangles each).
inline std::vector<Shape> test_shapes(double noise = 0.05) {
  std::vector<Shape> s;
  s.push_back({"sphere", make_sphere(1.0, 32), {}});
  s.push_back({"torus", make_torus(3.0, 1.0, 64, 20), {}});
  s.push_back({"cylinder", skewed_cylinder(1.0, 3.0, 32, 16), {}});
  for (auto& x : s) {
    normalize(x.reference);
    x.dual = centroid_dual(x.reference);
  }
  auto [hm, hd] = concave_hyperbolic_paraboloid(24);
  normalize(hm, hd);
  s.push_back({"hyperbolic_paraboloid", hm, hd});
  for (auto& x : s) add_noise(x.dual, noise);
  return s;
}

// ---- brute-force geometry, independent of the stage's CGAL code ----

//! Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
inline Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = p - b;
  double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  Vec3 cp = p - c;
  double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

inline double distance_to_surface(const TriMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.F)
    best = std::min(best, (p - closest_on_triangle(p, m.V[t[0]], m.V[t[1]], m.V[t[2]])).squaredNorm());
  return std::sqrt(best);
}

//! Input boundary: triangle edges used once, as segments.
inline std::vector<std::pair<Vec3, Vec3>> boundary_segments(const TriMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : m.F)
    for (int i = 0; i < 3; ++i) ++count[{std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])}];
  std::vector<std::pair<Vec3, Vec3>> s;
  for (const auto& [e, c] : count)
    if (c == 1) s.push_back({m.V[e.first], m.V[e.second]});
  return s;
}

inline double distance_to_segments(const std::vector<std::pair<Vec3, Vec3>>& segs, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : segs) {
    Vec3 ab = b - a;
    double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (a + t * ab)).squaredNorm());
  }
  return std::sqrt(best);
}

//! Vertices of p on an edge used by one face.
inline std::vector<int> boundary_vertices(const PolyMesh& p) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& f : p.F)
    for (size_t i = 0; i < f.size(); ++i) {
      int a = f[i], b = f[(i + 1) % f.size()];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<uint8_t> on(p.V.size(), 0);
  for (const auto& [e, c] : count)
    if (c == 1) on[e.first] = on[e.second] = 1;
  std::vector<int> out;
  for (int v = 0; v < p.num_vertices(); ++v)
    if (on[v]) out.push_back(v);
  return out;
}

}  // namespace dupin::planarize_test
