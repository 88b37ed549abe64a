// Tangent-plane intersection baseline: planar by construction, dual topology, degeneracy report.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "core/errors.h"
#include "core/mesh.h"
#include "generate/generators.h"
#include "measure/measure.h"
#include "tpi/tpi.h"

using namespace dupin;

namespace {

// Every dual face lies on the tangent plane of its input vertex, and the paper measure agrees.
void expect_planar(const TriMesh& m, const TpiResult& r, double tol) {
  const double scale = mean_edge_length(m);
  double worst_plane = 0;
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    const int v = r.face_vertex[f];
    for (int k : r.mesh.F[f])
      worst_plane = std::max(worst_plane, std::abs(r.vertex_normals[v].dot(r.mesh.V[k] - m.V[v])) / scale);
  }
  EXPECT_LT(worst_plane, tol);
  double worst = 0, worst_fit = 0;
  for (const auto& p : measure_planarity(r.mesh)) {
    worst = std::max(worst, p.max_percent);
    worst_fit = std::max(worst_fit, p.plane_distance);
  }
  EXPECT_LT(worst, tol);
  EXPECT_LT(worst_fit, tol);
}

}  // namespace

// Icosphere of frequency k: 12 valence-5 vertices, the rest valence 6. Its dual is closed with
// V* = F, E* = E, F* = V (χ = 2): 12 pentagons and 10k² − 10 hexagons, each face on its tangent plane.
TEST(Tpi, SpherePlanarClosedDual) {
  const TriMesh m = make_sphere(1.0, 32);
  const auto t = build_topology(m);
  const TpiResult r = compute_tpi(m, t);
  EXPECT_TRUE(r.degenerate.empty());
  EXPECT_EQ(r.mesh.num_faces(), m.num_vertices());
  EXPECT_EQ(r.mesh.num_vertices(), m.num_faces());
  expect_planar(m, r, 1e-9);
  const auto s = measure_structure(r.mesh);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.faces_by_degree, (std::map<int, int>{{5, 12}, {6, m.num_vertices() - 12}}));
  EXPECT_EQ(s.count(FaceType::HexConvex), m.num_vertices() - 12);
  EXPECT_GT(r.max_offset, 0);
  EXPECT_LT(r.max_offset, 1.0);  // on a sphere each dual vertex sits just above its triangle
  // Faces run CCW seen from outside: the fan-triangulated dual has positive signed volume.
  double volume = 0;
  for (const auto& F : r.mesh.F)
    for (size_t i = 1; i + 1 < F.size(); ++i)
      volume += r.mesh.V[F[0]].dot(r.mesh.V[F[i]].cross(r.mesh.V[F[i + 1]])) / 6;
  EXPECT_GT(volume, 4.0);  // ≈ 4π/3: faces lie on near-radial tangent planes of the unit sphere
  // The dual of a convex polyhedron's tangent planes circumscribes it: every dual vertex is
  // outside the unit sphere, and close to it for a fine mesh.
  for (const auto& p : r.mesh.V) {
    EXPECT_GT(p.norm(), 1.0);
    EXPECT_LT(p.norm(), 1.05);
  }
}

// Hyperbolic paraboloid on the triangular lattice: interior vertices have valence 6 except a few
// next to the clamped row ends, so the dual is hexagon-dominant; it is a disk (χ = 1, one loop).
TEST(Tpi, HyperbolicParaboloidPlanarDisk) {
  const TriMesh m = make_hyperbolic_paraboloid(1.0, 32);
  const auto t = build_topology(m);
  const TpiResult r = compute_tpi(m, t);
  EXPECT_TRUE(r.degenerate.empty());
  int interior = 0;
  for (int v = 0; v < m.num_vertices(); ++v) interior += !t.is_boundary_vertex[v];
  EXPECT_EQ(r.mesh.num_faces(), interior);
  expect_planar(m, r, 1e-9);
  const auto s = measure_structure(r.mesh);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_GT(s.faces_by_degree.at(6), 0.9 * s.num_faces);
}

// 18 rings: θ = 20°·j never hits the parabolic circles θ = ±90° where K = 0.
TEST(Tpi, TorusAllHexagons) {
  const TriMesh m = make_torus(3, 1, 48, 18);
  const auto t = build_topology(m);
  const TpiResult r = compute_tpi(m, t);
  EXPECT_TRUE(r.degenerate.empty());
  expect_planar(m, r, 1e-9);
  const auto s = measure_structure(r.mesh);
  EXPECT_EQ(s.euler_characteristic, 0);
  EXPECT_EQ(s.faces_by_degree, (std::map<int, int>{{6, m.num_vertices()}}));
}

// 20 rings put vertices exactly on θ = ±90°, where all normals are ±z: a triangle with two corners
// there has two identical planes. Those (and only triangles touching those rings) are reported.
TEST(Tpi, TorusParabolicCirclesAreReported) {
  const TriMesh m = make_torus(3, 1, 48, 20);
  const TpiResult r = compute_tpi(m, build_topology(m));
  EXPECT_GE(static_cast<int>(r.degenerate.size()), 2 * 48);
  for (int f : r.degenerate) {
    int on_circle = 0;
    for (int v : m.F[f]) on_circle += std::abs(std::abs(m.V[v].z()) - 1.0) < 1e-12;
    EXPECT_GE(on_circle, 1);
  }
  for (const auto& p : r.mesh.V) EXPECT_TRUE(p.allFinite());
}

// On a flat patch all tangent planes coincide: every triangle is degenerate and reported, and the
// regularised point is the centroid (the plane fixes the normal part, μ the tangential part).
TEST(Tpi, FlatPatchIsDegenerateAndRegularised) {
  TriMesh m = make_roof(1.0, 10);
  for (auto& p : m.V) p.z() = 0;
  const auto t = build_topology(m);
  const TpiResult r = compute_tpi(m, t);
  EXPECT_EQ(static_cast<int>(r.degenerate.size()), m.num_faces());
  for (int k = 0; k < r.mesh.num_vertices(); ++k) {
    const auto& F = m.F[r.vertex_triangle[k]];
    const Vec3 c = (m.V[F[0]] + m.V[F[1]] + m.V[F[2]]) / 3.0;
    EXPECT_LT((r.mesh.V[k] - c).norm(), 1e-12);
  }
}

// A gently curved patch where some planes are near-parallel: degenerate ones are reported and the
// rest are exact; raising the threshold reports more of them.
TEST(Tpi, ThresholdControlsDegeneracy) {
  const TriMesh m = make_roof(1.0, 24);
  const auto t = build_topology(m);
  const auto loose = compute_tpi(m, t, {.degenerate_condition = 1e-12});
  const auto strict = compute_tpi(m, t, {.degenerate_condition = 1e-2});
  EXPECT_LT(loose.degenerate.size(), strict.degenerate.size());
  EXPECT_GT(strict.degenerate.size(), 0u);
  for (const auto& p : strict.mesh.V) EXPECT_TRUE(p.allFinite());
}

TEST(Tpi, NoInteriorVertexThrows) {
  TriMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.F = {{0, 1, 2}};
  EXPECT_THROW(compute_tpi(m, build_topology(m)), TopologyError);
}

// Every generated shape: faces that touch no degenerate triangle are planar to rounding, and the
// dual of the interior keeps the surface's topology (χ and number of boundary loops).
TEST(Tpi, AllShapesPlanarWhereWellConditioned) {
  for (const auto& name : generator_names()) {
    SCOPED_TRACE(name);
    const TriMesh m = generate_shape(name, {.resolution = 32});
    const auto t = build_topology(m);
    const TpiResult r = compute_tpi(m, t);
    std::vector<uint8_t> bad(m.num_faces(), 0);
    for (int f : r.degenerate) bad[f] = 1;
    const auto planarity = measure_planarity(r.mesh);
    // Creased shapes: a dual face around a crease vertex takes planes from both sides, so TPI
    // (a method for smooth surfaces) promises no flatness there.
    // Flat shapes: every tangent plane is the same, so every dual vertex is regularised.
    const bool skipped = name == "folded_plate" || name == "box" || name == "cube" || name == "l_roof" ||
                         name == "capped_cylinder" || name == "disk" || name == "annulus" || name == "plate";
    int checked = 0;
    for (int f = 0; f < r.mesh.num_faces() && !skipped; ++f) {
      bool clean = true;
      for (int k : r.mesh.F[f]) clean &= !bad[r.vertex_triangle[k]];
      if (!clean) continue;
      ++checked;
      EXPECT_LT(planarity[f].max_percent, 1e-9) << "face " << f;
    }
    // The cylinder is developable: every tangent-plane triple is degenerate.
    if (name != "cylinder" && !skipped) { EXPECT_GT(checked, r.mesh.num_faces() / 2); }
    const auto s = measure_structure(r.mesh);
    EXPECT_TRUE(s.manifold);
    EXPECT_EQ(s.euler_characteristic, euler_characteristic(m, t));
    EXPECT_EQ(s.boundary_loops, static_cast<int>(t.boundary_loops.size()));
  }
}
