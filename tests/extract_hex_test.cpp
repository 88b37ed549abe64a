// Exact hex extraction (paper §6 "Hex-Mesh Generation"): structure on synthetic,
// exactly seamless parametrizations with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "core/errors.h"
#include "extract/extract.h"
#include "extract_test_util.h"

namespace dupin {
namespace {

using namespace testutil;

HexMesh run(const TriMesh& m, const TriTopology& t, const ParamResult& p, ExtractOptions o = {}) {
  return extract_hex_mesh(m, t, uniform_curvature(m, CurvatureClass::Elliptic), p, o);
}

TEST(ExtractHex, TorusAlignedAllHexagonsDegree3Euler0) {
  const TriMesh m = make_torus(3.0, 1.0, 60, 24);
  const TriTopology t = build_topology(m);
  for (int seed = 0; seed < 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0, 1);
    const ParamResult p = torus_param(m, t, 3.0, Vec2i(12, 0), Vec2i(-3, 6), Vec2(U(rng), U(rng)));
    const HexMesh hm = run(m, t, p);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << c.why;
    EXPECT_EQ(c.boundary_loops, 0);
    EXPECT_EQ(c.euler, 0);
    EXPECT_EQ(hm.report.euler_characteristic, 0);
    // Cells: |det(v1, v2)| = 72 lattice points in the fundamental domain.
    EXPECT_EQ(hm.mesh.num_faces(), 72);
    EXPECT_EQ(c.face_degree.size(), 1u);
    EXPECT_EQ(c.face_degree.begin()->first, 6);
    EXPECT_EQ(c.interior_not_degree3, 0);
    EXPECT_EQ(hm.mesh.num_vertices(), 2 * 72);
    EXPECT_EQ(hm.report.num_singular_faces, 0);
    for (const auto& v : hm.vertex_info) {
      ASSERT_TRUE(v.hex);
      for (int j = 0; j < 3; ++j) EXPECT_GE(v.neighbor[j], 0);
    }
  }
}

TEST(ExtractHex, TorusSheared) {
  // A non-orthogonal period lattice still tiles: |det| cells, all hexagons.
  const TriMesh m = make_torus(3.0, 1.0, 48, 20);
  const TriTopology t = build_topology(m);
  const ParamResult p = torus_param(m, t, 3.0, Vec2i(9, 2), Vec2i(-2, 5), Vec2(0.123, 0.456));
  const HexMesh hm = run(m, t, p);
  const PolyCheck c = check_polymesh(hm.mesh);
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_EQ(c.euler, 0);
  EXPECT_EQ(hm.mesh.num_faces(), 9 * 5 + 2 * 2);
  EXPECT_EQ(c.face_degree.at(6), hm.mesh.num_faces());
  EXPECT_EQ(c.interior_not_degree3, 0);
}

TEST(ExtractHex, PlanarSquareRandomLatticeTransforms) {
  const TriMesh m = make_square(24, 0.3, 7);
  const TriTopology t = build_topology(m);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(0, 1);
  for (int seed = 0; seed < 60; ++seed) {
    const double h = 0.12 + 0.1 * U(rng);
    const double angle = 2 * kPi * U(rng);
    const Vec2 off(4 * U(rng) - 2, 4 * U(rng) - 2);
    const int k = seed % 6;
    const ParamResult p = planar_param(m, t, h, angle, off, k);
    const HexMesh hm = run(m, t, p);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << "seed " << seed << ": " << c.why;
    EXPECT_EQ(c.boundary_loops, 1) << "seed " << seed;
    EXPECT_EQ(c.euler, 1) << "seed " << seed;
    EXPECT_EQ(c.interior_not_degree3, 0) << "seed " << seed;
    const auto inner = interior_face_degrees(hm.mesh, c);
    EXPECT_EQ(inner.size(), 1u) << "seed " << seed;
    if (!inner.empty()) { EXPECT_EQ(inner.begin()->first, 6); }
    // Area is preserved: the faces tile the square.
    double area = 0;
    for (const auto& F : hm.mesh.F)
      for (size_t i = 0; i < F.size(); ++i) {
        const Vec3& a = hm.mesh.V[F[i]];
        const Vec3& b = hm.mesh.V[F[(i + 1) % F.size()]];
        area += 0.5 * (a[0] * b[1] - a[1] * b[0]);
      }
    EXPECT_GT(area, 3.5) << "seed " << seed;  // boundary chords cut < 1/8 of the 4.0
    EXPECT_LE(area, 4.0 + 1e-9) << "seed " << seed;
  }
}

// (x, y) ↦ R^k·4(x, y) + off on an unjittered grid: lattice coordinates in 0.5 steps.
ParamResult grid_param(const TriMesh& m, const TriTopology& t, int k, double off) {
  std::vector<std::array<Vec2, 3>> uv(m.num_faces());
  const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Vec3& q = m.V[m.F[f][i]];
      uv[f][i] = R * snap(Vec2(q[0] * 4 + off, q[1] * 4 + off));
    }
  return param_from_corners(m, t, uv);
}

TEST(ExtractHex, DegenerateAlignmentsAreExact) {
  // Unjittered grid with lattice coordinates on half-integers: mesh vertices on bisectors,
  // diagonals along hex edges (a = b), hex vertices on triangle edges.
  const TriMesh m = make_square(16, 0.0);
  const TriTopology t = build_topology(m);
  for (int k = 0; k < 6; ++k)
    for (double off : {0.0, 0.5, 1.0 / 3.0}) {
      const HexMesh hm = run(m, t, grid_param(m, t, k, off));
      const PolyCheck c = check_polymesh(hm.mesh);
      ASSERT_TRUE(c.ok) << "k " << k << " off " << off << ": " << c.why;
      EXPECT_EQ(c.boundary_loops, 1);
      EXPECT_EQ(c.euler, 1);
      EXPECT_EQ(c.interior_not_degree3, 0);
      const auto inner = interior_face_degrees(hm.mesh, c);
      ASSERT_FALSE(inner.empty());
      EXPECT_EQ(inner.begin()->first, 6);
      EXPECT_EQ(inner.size(), 1u);
    }
}

TEST(ExtractHex, ConeGivesOnePentagon) {
  const ConeMesh cone = make_cone(20, 0.3);
  const TriTopology t = build_topology(cone.mesh);
  const ParamResult p = param_from_corners(cone.mesh, t, cone.uv, {{cone.apex, 1}});
  int rotated = 0;
  for (int h = 0; h < 3 * cone.mesh.num_faces(); ++h) rotated += p.rotation[h] != 0;
  ASSERT_GT(rotated, 0);  // the seam really carries a rotation
  const HexMesh hm = run(cone.mesh, t, p);
  const PolyCheck c = check_polymesh(hm.mesh);
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_EQ(c.boundary_loops, 1);
  EXPECT_EQ(c.euler, 1);
  EXPECT_EQ(c.interior_not_degree3, 0);
  const auto inner = interior_face_degrees(hm.mesh, c);
  EXPECT_EQ(inner.at(5), 1);
  EXPECT_EQ(inner.size(), 2u);  // pentagon + hexagons
  EXPECT_EQ(hm.report.num_singular_faces, 1);
  int singular_pentagons = 0;
  for (int f = 0; f < hm.mesh.num_faces(); ++f)
    singular_pentagons += hm.face_info[f].singular && hm.mesh.F[f].size() == 5;
  EXPECT_EQ(singular_pentagons, 1);
}

TEST(ExtractHex, CylinderTwoBoundaryLoops) {
  const TriMesh m = make_cylinder(1.0, 2.0, 48, 16);
  const TriTopology t = build_topology(m);
  for (int seed = 0; seed < 6; ++seed) {
    const ParamResult p = cylinder_param(m, t, 1.0, 8, Vec2(0.1 * seed, 0.37 * seed), seed);
    const HexMesh hm = run(m, t, p);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << c.why;
    EXPECT_EQ(c.boundary_loops, 2);
    EXPECT_EQ(c.euler, 0);
    EXPECT_EQ(c.interior_not_degree3, 0);
    const auto inner = interior_face_degrees(hm.mesh, c);
    EXPECT_EQ(inner.size(), 1u);
    EXPECT_EQ(inner.begin()->first, 6);
  }
}

TEST(ExtractHex, HyperbolicParaboloidOneBoundaryLoop) {
  const TriMesh m = make_hyperbolic_paraboloid(1.0, 24);
  const TriTopology t = build_topology(m);
  const ParamResult p = heightfield_param(m, t, 0.15, 0.3, Vec2(0.2, 0.7));
  const HexMesh hm = run(m, t, p);
  const PolyCheck c = check_polymesh(hm.mesh);
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_EQ(c.boundary_loops, 1);
  EXPECT_EQ(c.euler, 1);
  EXPECT_EQ(c.interior_not_degree3, 0);
  // Every output vertex lies on the surface z = x·y (barycentric lift of a fine mesh).
  for (const auto& v : hm.mesh.V) EXPECT_NEAR(v[2], v[0] * v[1], 5e-3);
  // The square's four corners are kept.
  int corners = 0;
  for (const auto& v : hm.mesh.V) corners += std::abs(std::abs(v[0]) - 1) < 1e-12 && std::abs(std::abs(v[1]) - 1) < 1e-12;
  EXPECT_EQ(corners, 4);
}

TEST(ExtractHex, AlternativesLieAlongHexEdges) {
  // Planar, linear map: the alternatives are exactly h − δ·e_j, i.e. on the segment toward the
  // neighbour's opposite side at δ·(edge length).
  const TriMesh m = make_square(20, 0.2, 3);
  const TriTopology t = build_topology(m);
  const ParamResult p = planar_param(m, t, 0.2, 0.4, Vec2(0.3, 0.1));
  const HexMesh hm = run(m, t, p);
  int checked = 0;
  for (int v = 0; v < hm.mesh.num_vertices(); ++v) {
    const HexVertex& hv = hm.vertex_info[v];
    if (!hv.hex) continue;
    for (int j = 0; j < 3; ++j) {
      const int w = hv.neighbor[j];
      if (w < 0 || !hm.vertex_info[w].hex) continue;
      const Vec3 x = hm.mesh.V[v], y = hm.mesh.V[w];
      const double len = (y - x).norm();
      // Edge length in the plane is h·R (R = 1/√3 in lattice units).
      EXPECT_NEAR(len, 0.2 / std::sqrt(3.0), 1e-6);
      for (int a = 0; a < 2; ++a) {
        const double delta = a == 0 ? 0.25 : 0.5;
        const Vec3 expect = x - delta * (y - x);
        // Clipped at the boundary otherwise.
        if (std::abs(expect[0]) < 0.99 && std::abs(expect[1]) < 0.99) {
          EXPECT_NEAR((hv.alternative[j][a] - expect).norm(), 0, 1e-6);
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

// Sorted output vertex positions, to compare meshes independent of numbering.
std::vector<std::array<double, 3>> sorted_positions(const PolyMesh& pm) {
  std::vector<std::array<double, 3>> p;
  for (const auto& v : pm.V) p.push_back({v[0], v[1], v[2]});
  std::sort(p.begin(), p.end());
  return p;
}

TEST(ExtractHex, PerFaceRandomChartsGiveTheSameMesh) {
  // Re-chart every triangle by its own random R^k·+t: every interior edge becomes a cut with a
  // rotation; stitching through the transitions must give exactly the uncut result.
  const TriMesh m = make_square(20, 0.3, 9);
  const TriTopology t = build_topology(m);
  const ParamResult p = planar_param(m, t, 0.17, 0.7, Vec2(0.31, -0.42));
  const HexMesh ref = run(m, t, p);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    auto uv = p.uv;
    for (auto& P : uv) {
      const Eigen::Matrix2d R = lattice_rotation(int(rng() % 6)).cast<double>();
      const Vec2 tr(int(rng() % 21) - 10, int(rng() % 21) - 10);
      for (auto& x : P) x = R * x + tr;
    }
    const ParamResult q = param_from_corners(m, t, uv);
    int cuts = 0;
    for (auto c : q.is_cut) cuts += c;
    ASSERT_GT(cuts, t.num_edges() / 2);
    const HexMesh hm = run(m, t, q);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << c.why;
    EXPECT_EQ(hm.mesh.num_faces(), ref.mesh.num_faces());
    EXPECT_EQ(hm.mesh.num_vertices(), ref.mesh.num_vertices());
    const auto a = sorted_positions(hm.mesh), b = sorted_positions(ref.mesh);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(a[i][d], b[i][d], 1e-9);
  }
}

TEST(ExtractHex, MirroredParamIsAccepted) {
  const TriMesh m = make_square(16, 0.3, 2);
  const TriTopology t = build_topology(m);
  const ParamResult p = planar_param(m, t, 0.2, 0.3, Vec2(0.1, 0.2));
  auto uv = p.uv;
  for (auto& P : uv)
    for (auto& x : P) x = Vec2(x[1], x[0]);
  const HexMesh a = run(m, t, p), b = run(m, t, param_from_corners(m, t, uv));
  const PolyCheck c = check_polymesh(b.mesh);
  ASSERT_TRUE(c.ok) << c.why;
  EXPECT_EQ(a.mesh.num_faces(), b.mesh.num_faces());
  // Same orientation as the input: faces counter-clockwise seen from +z.
  for (const auto& F : b.mesh.F) {
    double area = 0;
    for (size_t i = 0; i < F.size(); ++i) {
      const Vec3& x = b.mesh.V[F[i]];
      const Vec3& y = b.mesh.V[F[(i + 1) % F.size()]];
      area += x[0] * y[1] - x[1] * y[0];
    }
    EXPECT_GT(area, 0);
  }
}

TEST(ExtractHex, NoDuplicatedVertices) {
  for (double jitter : {0.0, 0.3}) {
    const TriMesh m = make_square(16, jitter, 4);
    const TriTopology t = build_topology(m);
    const ParamResult p = jitter == 0 ? planar_param(m, t, 0.25, 0.0, Vec2(0, 0))
                                      : planar_param(m, t, 0.13, 1.1, Vec2(0.5, 0.25));
    const HexMesh hm = run(m, t, p);
    const auto v = sorted_positions(hm.mesh);
    for (size_t i = 1; i < v.size(); ++i) {
      const double d = std::hypot(v[i][0] - v[i - 1][0], v[i][1] - v[i - 1][1], v[i][2] - v[i - 1][2]);
      EXPECT_GT(d, 1e-9) << "jitter " << jitter;
    }
  }
}

TEST(ExtractHex, BoundarySliversAreMerged) {
  const TriMesh m = make_square(20, 0.3, 6);
  const TriTopology t = build_topology(m);
  const double h = 0.3;
  const double cell_area = h * h * std::sqrt(3.0) / 2;  // fundamental domain of the lattice
  auto min_face_area = [](const PolyMesh& pm) {
    double lo = 1e30;
    for (const auto& F : pm.F) {
      double a = 0;
      for (size_t i = 0; i < F.size(); ++i) {
        const Vec3& x = pm.V[F[i]];
        const Vec3& y = pm.V[F[(i + 1) % F.size()]];
        a += 0.5 * (x[0] * y[1] - x[1] * y[0]);
      }
      lo = std::min(lo, a);
    }
    return lo;
  };
  int merged_total = 0;
  double smallest_kept = 1e30;
  for (int seed = 0; seed < 10; ++seed) {
    const ParamResult p = planar_param(m, t, h, 0.37 * seed, Vec2(0.11 * seed, 0.23 * seed));
    const HexMesh keep = run(m, t, p, {.sliver_fraction = 0});
    const HexMesh merged = run(m, t, p, {.sliver_fraction = 0.2});
    const PolyCheck c = check_polymesh(merged.mesh);
    ASSERT_TRUE(c.ok) << c.why;
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundary_loops, 1);
    EXPECT_EQ(keep.mesh.num_faces() - merged.mesh.num_faces(), merged.report.merged_slivers);
    // Dropping the hex vertex a merged sliver leaves behind (now between two cells) straightens
    // the neighbour's border, so the polygon may lose a little of the cell's area: allow half.
    EXPECT_GE(min_face_area(merged.mesh), 0.1 * cell_area) << "seed " << seed;
    smallest_kept = std::min(smallest_kept, min_face_area(keep.mesh));
    merged_total += merged.report.merged_slivers;
  }
  EXPECT_GT(merged_total, 0);
  EXPECT_LT(smallest_kept, 0.05 * cell_area);  // without merging there are real slivers
}

// A fraction of a full cell, below 1 (extract.h's table): 1 would merge every boundary cell.
TEST(ExtractHex, SliverFractionOutsideItsRangeIsRefused) {
  const TriMesh m = make_square(4, 0.3, 6);
  const TriTopology t = build_topology(m);
  const ParamResult p = planar_param(m, t, 0.3, 0, Vec2(0, 0));
  for (double s : {-0.01, 1.0}) {
    try {
      run(m, t, p, {.sliver_fraction = s});
      ADD_FAILURE() << s << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "extract.sliver_fraction") << s;
    }
  }
  EXPECT_NO_THROW(run(m, t, p, {.sliver_fraction = 0.99}));
}

TEST(ExtractHex, FlippedAndDegenerateTrianglesBecomeFillFaces) {
  const TriMesh m = make_square(20, 0.2, 8);
  const TriTopology t = build_topology(m);
  const ParamResult base = planar_param(m, t, 0.2, 0.3, Vec2(0.2, 0.1));
  // Vertex near the middle, and one of its neighbours.
  int v = -1, w = -1;
  double best = 1e9;
  for (int i = 0; i < m.num_vertices(); ++i)
    if (m.V[i].head<2>().norm() < best) best = m.V[i].head<2>().norm(), v = i;
  for (const auto& F : m.F)
    for (int c = 0; c < 3; ++c)
      if (F[c] == v) w = F[(c + 1) % 3];
  for (int mode = 0; mode < 2; ++mode) {
    ParamResult p = base;
    Vec2 target = Vec2::Zero();
    for (int f = 0; f < m.num_faces(); ++f)
      for (int c = 0; c < 3; ++c)
        if (m.F[f][c] == w) target = p.uv[f][c];
    for (int f = 0; f < m.num_faces(); ++f)
      for (int c = 0; c < 3; ++c)
        if (m.F[f][c] == v) {
          // mode 0: fold v over its neighbour w (flips), mode 1: onto w (two zero-area triangles).
          Vec2& x = p.uv[f][c];
          x = mode == 0 ? Vec2(snap(x + 2.0 * (target - x))) : target;
        }
    int nonpositive = 0;
    for (const auto& P : p.uv) {
      const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0];
      nonpositive += e1[0] * e2[1] - e1[1] * e2[0] <= 0;
    }
    ASSERT_GT(nonpositive, 0);
    const HexMesh hm = run(m, t, p);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << "mode " << mode << ": " << c.why;
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundary_loops, 1);
    EXPECT_EQ(hm.report.unusable_triangles, nonpositive);
    EXPECT_EQ(hm.report.filled_regions, 1);
  }
}

TEST(ExtractHex, TenThousandTrianglesBothOverlays) {
  // Timing lives in bench/ (dupin-bench); here only the result.
  const TriMesh m = make_torus(3.0, 1.0, 100, 50);  // 10,000 triangles
  const TriTopology t = build_topology(m);
  const ParamResult p = torus_param(m, t, 3.0, Vec2i(24, 0), Vec2i(-6, 12), Vec2(0.3, 0.6));
  for (ExtractOverlay ov : {ExtractOverlay::Arrangement, ExtractOverlay::Clipping}) {
    const HexMesh hm = run(m, t, p, {.overlay = ov});
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << c.why;
    EXPECT_EQ(hm.mesh.num_faces(), 24 * 12);
    EXPECT_EQ(c.euler, 0);
  }
}

// The two overlays compute the same arrangement faces: identical meshes, also in the degenerate
// alignments (mesh vertices on bisectors, hex edges along triangle edges, hex vertices on edges).
void expect_same_mesh(const HexMesh& a, const HexMesh& b, const std::string& what) {
  ASSERT_EQ(a.mesh.num_faces(), b.mesh.num_faces()) << what;
  ASSERT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices()) << what;
  EXPECT_EQ(a.report.num_pieces, b.report.num_pieces) << what;
  EXPECT_EQ(a.report.num_singular_faces, b.report.num_singular_faces) << what;
  EXPECT_EQ(a.report.num_boundary_faces, b.report.num_boundary_faces) << what;
  EXPECT_EQ(a.report.euler_characteristic, b.report.euler_characteristic) << what;
  const auto pa = sorted_positions(a.mesh), pb = sorted_positions(b.mesh);
  for (size_t i = 0; i < pa.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(pa[i][d], pb[i][d], 1e-9) << what << " vertex " << i;
  std::vector<size_t> da, db;
  for (const auto& f : a.mesh.F) da.push_back(f.size());
  for (const auto& f : b.mesh.F) db.push_back(f.size());
  std::sort(da.begin(), da.end());
  std::sort(db.begin(), db.end());
  EXPECT_EQ(da, db) << what;
}

TEST(ExtractHex, FoldedParametrizationsGiveManifoldMeshes) {
  // Random folds (vertices pushed past a neighbour: flipped triangles) leave fill faces, and next
  // to them cells with fewer than three corners, which are merged into a neighbour.
  const TriMesh m = make_square(20, 0.2, 8);
  const TriTopology t = build_topology(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  int with_thin_cells = 0, with_flips = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ParamResult p = planar_param(m, t, 0.1 + 0.15 * U(rng), 2 * kPi * U(rng), Vec2(U(rng), U(rng)));
    for (int q = 0; q <= trial % 3; ++q) {
      const int f0 = int(rng() % m.num_faces());
      const int v = m.F[f0][0], w = m.F[f0][1];
      const double k = 1.2 + 1.5 * U(rng);
      if (t.is_boundary_vertex[v]) continue;
      Vec2 target = Vec2::Zero();
      for (int f = 0; f < m.num_faces(); ++f)
        for (int c = 0; c < 3; ++c)
          if (m.F[f][c] == w) target = p.uv[f][c];
      for (int f = 0; f < m.num_faces(); ++f)
        for (int c = 0; c < 3; ++c)
          if (m.F[f][c] == v) p.uv[f][c] = snap(Vec2(p.uv[f][c] + k * (target - p.uv[f][c])));
    }
    const HexMesh hm = run(m, t, p);
    const PolyCheck c = check_polymesh(hm.mesh);
    ASSERT_TRUE(c.ok) << "trial " << trial << ": " << c.why;
    EXPECT_EQ(c.euler, 1) << "trial " << trial;
    EXPECT_EQ(c.boundary_loops, 1) << "trial " << trial;
    with_flips += hm.report.unusable_triangles > 0;
    with_thin_cells += hm.report.merged_thin_cells > 0;
  }
  EXPECT_GT(with_flips, 30);
  EXPECT_GT(with_thin_cells, 3);
}

TEST(ExtractHex, DefaultOverlayIsTheClipper) {
  EXPECT_EQ(ExtractOptions{}.overlay, ExtractOverlay::Clipping);
}

TEST(ExtractHex, ArrangementAndClippingAgree) {
  const TriMesh m = make_square(24, 0.3, 7);
  const TriTopology t = build_topology(m);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(0, 1);
  for (int seed = 0; seed < 20; ++seed) {
    const ParamResult p = planar_param(m, t, 0.12 + 0.1 * U(rng), 2 * kPi * U(rng),
                                       Vec2(4 * U(rng) - 2, 4 * U(rng) - 2), seed % 6);
    expect_same_mesh(run(m, t, p, {.overlay = ExtractOverlay::Arrangement}),
                     run(m, t, p, {.overlay = ExtractOverlay::Clipping}), "seed " + std::to_string(seed));
  }
  const TriMesh g = make_square(16, 0.0);
  const TriTopology tg = build_topology(g);
  for (int k = 0; k < 6; ++k)
    for (double off : {0.0, 0.5, 1.0 / 3.0}) {
      const ParamResult p = grid_param(g, tg, k, off);
      expect_same_mesh(run(g, tg, p, {.overlay = ExtractOverlay::Arrangement}),
                       run(g, tg, p, {.overlay = ExtractOverlay::Clipping}),
                       "degenerate k " + std::to_string(k) + " off " + std::to_string(off));
    }
  // Full-precision (not dyadic) coordinates: 3·(a, b) is inexact in double, so the arrangement
  // takes its exact lazy corners.
  for (int k = 0; k < 6; ++k) {
    std::vector<std::array<Vec2, 3>> uv(m.num_faces());
    const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
    for (int f = 0; f < m.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) {
        const Vec3& q = m.V[m.F[f][i]];
        uv[f][i] = R * Vec2(q[0] * 3.7 + 1.0 / 3.0, q[1] * 3.7 + 1.0 / 7.0 + q[0] / 11.0);
      }
    expect_same_mesh(run(m, t, param_from_corners(m, t, uv), {.overlay = ExtractOverlay::Arrangement}),
                     run(m, t, param_from_corners(m, t, uv), {.overlay = ExtractOverlay::Clipping}),
                     "full precision k " + std::to_string(k));
  }
}

}  // namespace
}  // namespace dupin

