// Stage 0 repair passes (io/repair.h), each alone on a small hand-built mesh with a known answer:
// what it changes, what it reports, and what it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "io/repair.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {

// Soup as the passes after triangulate_faces see it: every element its own source.
TriangleSoup soup(std::vector<Vec3> V, std::vector<std::array<int, 3>> T) {
  TriangleSoup s;
  s.V = std::move(V);
  s.source_vertex.resize(s.V.size());
  std::iota(s.source_vertex.begin(), s.source_vertex.end(), 0);
  s.T = std::move(T);
  s.source_face.resize(s.T.size());
  std::iota(s.source_face.begin(), s.source_face.end(), 0);
  return s;
}

std::vector<Vec3> unit_square() { return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}; }

// The corner tetrahedron (origin and the unit points on the axes), every face pointing inward.
TriangleSoup inward_tetrahedron() {
  return soup({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
              {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

double signed_volume(const TriangleSoup& s) {
  double v = 0;
  for (const auto& f : s.T) v += s.V[f[0]].dot(s.V[f[1]].cross(s.V[f[2]])) / 6;
  return v;
}

}  // namespace

// ------------------------------------------------------------------------------- check_raw_mesh

TEST(IoRepair, CheckRawMeshCountsTrianglesAndCollapsedCorners) {
  PolyMesh m;
  m.V = unit_square();
  m.V.emplace_back(2, 0, 0);
  m.F = {{0, 1, 2, 3}, {1, 4, 2, 2}};  // a quad and Rhino's triangle-as-quad
  ValidationReport rep;
  EXPECT_EQ(check_raw_mesh(m, {}, rep), 3);
  const Repair* r = find_repair(rep, "collapse_repeated_corner");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_TRUE(contains(r->message, "faces[1]")) << r->message;
  EXPECT_EQ(rep.repairs.size(), 1u);
}

TEST(IoRepair, CheckRawMeshRejectsARepeatedVertex) {
  PolyMesh m;
  m.V = unit_square();
  m.F = {{0, 1, 2}, {0, 1, 0, 3}};
  ValidationReport rep;
  auto e = expect_error<InvalidInput>([&] { check_raw_mesh(m, {}, rep); });
  EXPECT_EQ(e.field(), "faces[1]");
  m.F = {{0, 1, 4}};
  EXPECT_EQ(expect_error<InvalidInput>([&] { check_raw_mesh(m, {}, rep); }).field(), "faces[0][2]");
  m.F = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_THROW(check_raw_mesh(m, {.max_faces = 1}, rep), TooLarge);
}

// ------------------------------------------------------------------------------- weld_vertices

TEST(IoRepair, WeldJoinsTheFirstKeptVertexInReach) {
  // tolerance 0.1 x diagonal 1: 0.06 joins 0; 0.12 is within reach of 0.06 only, which is not
  // kept, so it stays (greedy, in index order).
  std::vector<Vec3> V = {Vec3(0, 0, 0), Vec3(0.06, 0, 0), Vec3(0.12, 0, 0), Vec3(1, 0, 0)};
  ValidationReport rep;
  WeldResult w = weld_vertices(V, 0.1, rep);
  EXPECT_EQ(w.representative, (std::vector<int>{0, 0, 2, 3}));
  EXPECT_DOUBLE_EQ(w.diagonal, 1.0);
  EXPECT_TRUE(w.far_outliers.empty());
  const Repair* r = find_repair(rep, "weld");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_TRUE(contains(r->message, "vertices[1] onto vertices[0]")) << r->message;
}

TEST(IoRepair, WeldKeepsDistinctVerticesAndRefusesAnOverflowingBox) {
  ValidationReport rep;
  EXPECT_EQ(weld_vertices(unit_square(), 1e-7, rep).representative, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(rep.repairs.empty());
  std::vector<Vec3> big = {Vec3(-1e308, 0, 0), Vec3(1e308, 0, 0)};
  EXPECT_THROW(weld_vertices(big, 1e-7, rep), InvalidInput);
}

// --------------------------------------------------------------------------- triangulate_faces

TEST(IoRepair, TriangulateDropsFacesDegenerateAfterTheWeld) {
  PolyMesh m;
  m.V = unit_square();
  m.V.emplace_back(1, 1e-9, 0);     // 4, welded onto 1
  m.F = {{0, 1, 2, 3}, {0, 1, 4}};  // a quad; a triangle left with 2 distinct vertices
  ValidationReport rep;
  TriangleSoup s = triangulate_faces(m, {0, 1, 2, 3, 1}, rep);
  ASSERT_EQ(s.T.size(), 2u);
  EXPECT_EQ(s.source_face, (std::vector<int>{0, 0}));
  for (const auto& t : s.T)
    for (int v : t) EXPECT_LT(v, 4);
  EXPECT_EQ(s.V.size(), m.V.size());
  EXPECT_EQ(s.source_vertex, (std::vector<int>{0, 1, 2, 3, 4}));
  ASSERT_NE(find_repair(rep, "drop_degenerate"), nullptr);
  EXPECT_EQ(find_repair(rep, "drop_degenerate")->count, 1);
  EXPECT_TRUE(contains(find_repair(rep, "drop_degenerate")->message, "faces[1]"));
  ASSERT_NE(find_repair(rep, "triangulate"), nullptr);
  EXPECT_EQ(find_repair(rep, "triangulate")->count, 1);
}

TEST(IoRepair, TriangulateSplitsAFacePinchedByTheWeld) {
  // A hexagon whose corner 3 welds onto corner 0: two triangles meeting at vertex 0.
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 0, 1e-12), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  m.F = {{0, 1, 2, 3, 4, 5}};
  ValidationReport rep;
  TriangleSoup s = triangulate_faces(m, {0, 1, 2, 0, 4, 5}, rep);
  ASSERT_EQ(s.T.size(), 2u);
  EXPECT_EQ(s.source_face, (std::vector<int>{0, 0}));
  std::vector<std::array<int, 3>> sorted = s.T;
  for (auto& t : sorted) std::sort(t.begin(), t.end());
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 4, 5}}));
  ASSERT_NE(find_repair(rep, "split_pinched_face"), nullptr);
  EXPECT_EQ(find_repair(rep, "split_pinched_face")->count, 1);
  EXPECT_EQ(find_repair(rep, "triangulate"), nullptr);  // the loops are triangles already
}

// -------------------------------------------------------------------- drop_zero_area_triangles

TEST(IoRepair, DropZeroAreaKeepsOnlyTrianglesAboveTheThreshold) {
  TriangleSoup s = soup({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)},
                        {{0, 1, 2}, {0, 1, 3}, {0, 3, 4}});  // areas 0.5, 0 (collinear), 2
  ValidationReport rep;
  drop_zero_area_triangles(s, 0.5, 1.0, rep);  // area <= 0.5 x 1² goes
  EXPECT_EQ(s.T, (std::vector<std::array<int, 3>>{{0, 3, 4}}));
  EXPECT_EQ(s.source_face, (std::vector<int>{2}));
  const Repair* r = find_repair(rep, "drop_zero_area");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 2);
  EXPECT_TRUE(contains(r->message, "faces[0], faces[1]")) << r->message;
}

// -------------------------------------------------------------------- drop_duplicate_triangles

TEST(IoRepair, DropDuplicatesKeepsTheFirstOfEitherOrientation) {
  TriangleSoup s = soup(unit_square(), {{0, 1, 2}, {2, 1, 0}, {1, 2, 3}, {1, 2, 0}});
  ValidationReport rep;
  drop_duplicate_triangles(s, rep);
  EXPECT_EQ(s.T, (std::vector<std::array<int, 3>>{{0, 1, 2}, {1, 2, 3}}));
  EXPECT_EQ(s.source_face, (std::vector<int>{0, 2}));
  const Repair* r = find_repair(rep, "drop_duplicate_face");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 2);
  EXPECT_TRUE(contains(r->message, "faces[1], faces[3]")) << r->message;
}

TEST(IoRepair, CheckTrianglesLeftNamesTheFarOutlier) {
  TriangleSoup empty = soup(unit_square(), {});
  EXPECT_EQ(expect_error<TopologyError>([&] { check_triangles_left(empty, {}); }).field(), "faces");
  WeldResult w;
  w.far_outliers = {3};
  EXPECT_EQ(expect_error<TopologyError>([&] { check_triangles_left(empty, w); }).field(), "vertices[3]");
  EXPECT_NO_THROW(check_triangles_left(soup(unit_square(), {{0, 1, 2}}), {}));
}

// ----------------------------------------------------------------------------- pair_half_edges

TEST(IoRepair, PairHalfEdgesFindsTwinsAndTheirDirection) {
  // Half-edge 3t + i runs T[t][i] → T[t][i+1]: 2 is 2→0 in the first triangle.
  HalfEdgeTwins tw = pair_half_edges(soup(unit_square(), {{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(tw.opposite, (std::vector<int>{-1, -1, 3, 2, -1, -1}));
  EXPECT_EQ(tw.same_dir, (std::vector<uint8_t>{0, 0, 0, 0, 0, 0}));
  tw = pair_half_edges(soup(unit_square(), {{0, 1, 2}, {0, 3, 2}}));  // second one reversed
  EXPECT_EQ(tw.opposite, (std::vector<int>{-1, -1, 5, -1, -1, 2}));
  EXPECT_EQ(tw.same_dir, (std::vector<uint8_t>{0, 0, 1, 0, 0, 1}));
}

TEST(IoRepair, PairHalfEdgesRejectsAnEdgeOfThreeTriangles) {
  std::vector<Vec3> V = unit_square();
  V.emplace_back(0.5, 0.5, 1);
  auto e = expect_error<TopologyError>([&] { pair_half_edges(soup(V, {{0, 1, 2}, {0, 2, 3}, {0, 4, 2}})); });
  EXPECT_TRUE(contains(e.what(), "edge (0, 2) is shared by 3 faces")) << e.what();
}

// ------------------------------------------------------------------------- orient_consistently

TEST(IoRepair, OrientFlipsTheMinorityAndUpdatesTheTwins) {
  // A strip of three triangles: the first is reversed against the other two. Its shared edge
  // moves from corner 0 to corner 2 when it is flipped, so the twins must follow.
  TriangleSoup s = soup({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(0, 2, 0)},
                        {{2, 1, 0}, {1, 3, 2}, {2, 3, 4}});
  HalfEdgeTwins tw = pair_half_edges(s);
  ValidationReport rep;
  orient_consistently(s, tw, true, rep);
  EXPECT_EQ(s.T, (std::vector<std::array<int, 3>>{{2, 0, 1}, {1, 3, 2}, {2, 3, 4}}));
  const Repair* r = find_repair(rep, "flip");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_EQ(find_repair(rep, "orient_outward"), nullptr);  // open: no inside to face away from
  HalfEdgeTwins fresh = pair_half_edges(s);
  EXPECT_EQ(tw.opposite, fresh.opposite);
  EXPECT_EQ(tw.same_dir, fresh.same_dir);
  for (uint8_t d : tw.same_dir) EXPECT_EQ(d, 0);
}

TEST(IoRepair, OrientTurnsAClosedComponentOutward) {
  TriangleSoup s = inward_tetrahedron();
  ASSERT_LT(signed_volume(s), 0);
  HalfEdgeTwins tw = pair_half_edges(s);
  ValidationReport rep;
  orient_consistently(s, tw, true, rep);
  EXPECT_GT(signed_volume(s), 0);
  ASSERT_NE(find_repair(rep, "orient_outward"), nullptr);
  EXPECT_EQ(find_repair(rep, "orient_outward")->count, 1);
  EXPECT_EQ(find_repair(rep, "flip"), nullptr);
  // fix_orientation off: a consistent inward surface is left as it is.
  TriangleSoup t = inward_tetrahedron();
  tw = pair_half_edges(t);
  ValidationReport rep2;
  orient_consistently(t, tw, false, rep2);
  EXPECT_EQ(t.T, inward_tetrahedron().T);
  EXPECT_TRUE(rep2.repairs.empty());
}

TEST(IoRepair, OrientRefusesInconsistencyWhenFixingIsOffAndAMoebiusStrip) {
  TriangleSoup s = soup(unit_square(), {{0, 1, 2}, {0, 3, 2}});
  HalfEdgeTwins tw = pair_half_edges(s);
  ValidationReport rep;
  auto e = expect_error<TopologyError>([&] { orient_consistently(s, tw, false, rep); });
  EXPECT_TRUE(contains(e.what(), "fix_orientation is off")) << e.what();
  // Möbius strip: five quads (top t_i = i, bottom b_i = 5 + i), the last one glued back twisted.
  std::vector<Vec3> V;
  for (int i = 0; i < 10; ++i) V.emplace_back(i % 5, i / 5, 0);
  std::vector<std::array<int, 3>> T;
  for (int i = 0; i < 5; ++i) {
    int t = i, b = 5 + i, tn = i < 4 ? i + 1 : 5, bn = i < 4 ? 6 + i : 0;  // twist: t4 → b0, b4 → t0
    T.push_back({t, b, bn});
    T.push_back({t, bn, tn});
  }
  TriangleSoup m = soup(V, T);
  tw = pair_half_edges(m);
  e = expect_error<TopologyError>([&] { orient_consistently(m, tw, true, rep); });
  EXPECT_TRUE(contains(e.what(), "not orientable")) << e.what();
}

// ------------------------------------------------------------------ split_nonmanifold_vertices

TEST(IoRepair, SplitGivesTheSecondFanOfABowTieItsOwnVertex) {
  // Two triangles that share only vertex 0.
  std::vector<Vec3> V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  TriangleSoup s = soup(V, {{0, 1, 2}, {0, 3, 4}});
  HalfEdgeTwins tw = pair_half_edges(s);
  ValidationReport rep;
  split_nonmanifold_vertices(s, tw, true, rep);
  ASSERT_EQ(s.V.size(), 6u);
  EXPECT_EQ(s.V[5], V[0]);
  EXPECT_EQ(s.source_vertex, (std::vector<int>{0, 1, 2, 3, 4, 0}));
  EXPECT_EQ(s.T, (std::vector<std::array<int, 3>>{{0, 1, 2}, {5, 3, 4}}));
  const Repair* r = find_repair(rep, "split_nonmanifold_vertex");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  TriangleSoup t = soup(V, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(expect_error<TopologyError>([&] { split_nonmanifold_vertices(t, tw, false, rep); }).field(),
            "vertices[0]");
}

TEST(IoRepair, SplitLeavesAManifoldFanAlone) {
  TriangleSoup s = soup(unit_square(), {{0, 1, 2}, {0, 2, 3}});
  HalfEdgeTwins tw = pair_half_edges(s);
  ValidationReport rep;
  split_nonmanifold_vertices(s, tw, false, rep);
  EXPECT_EQ(s.V.size(), 4u);
  EXPECT_EQ(s.T, (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_TRUE(rep.repairs.empty());
}

// --------------------------------------------------------------------------- compact_vertices

TEST(IoRepair, CompactDropsWeldedAndUnreferencedVertices) {
  // 3 was welded onto 0 (always goes), 4 is used by no triangle (goes when asked).
  std::vector<Vec3> V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1e-9), Vec3(5, 5, 5)};
  const std::vector<int> rep_of = {0, 1, 2, 0, 4};
  ValidatedMesh out;
  compact_vertices(soup(V, {{2, 0, 1}}), rep_of, true, out);
  EXPECT_EQ(out.mesh.V, (std::vector<Vec3>{V[0], V[1], V[2]}));
  EXPECT_EQ(out.mesh.F, (std::vector<std::array<int, 3>>{{2, 0, 1}}));
  EXPECT_EQ(out.source_vertex, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(out.source_face, (std::vector<int>{0}));
  const Repair* r = find_repair(out.report, "drop_unreferenced");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_TRUE(contains(r->message, "vertices[4]")) << r->message;
  ValidatedMesh keep;
  compact_vertices(soup(V, {{2, 0, 1}}), rep_of, false, keep);
  EXPECT_EQ(keep.mesh.V.size(), 4u);
  EXPECT_EQ(keep.source_vertex, (std::vector<int>{0, 1, 2, 4}));
  EXPECT_TRUE(keep.report.repairs.empty());
}

// --------------------------------------------------------------------------- label_components

TEST(IoRepair, LabelComponentsCountsPiecesAndBoundaries) {
  ValidatedMesh out;
  out.mesh.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0)};
  out.mesh.F = {{0, 1, 2}, {3, 4, 5}};
  label_components(out);
  EXPECT_EQ(out.report.components, 2);
  EXPECT_NE(out.component[0], out.component[1]);
  EXPECT_EQ(out.report.boundary_loops, 2);
  EXPECT_EQ(out.report.euler_characteristic, 2);  // 6 - 6 + 2
  EXPECT_EQ(out.report.output_vertices, 6);
  EXPECT_EQ(out.report.output_faces, 2);
  EXPECT_EQ(out.topology.opposite.size(), 6u);
}
