// Feature curves (features stage): creases found by the dihedral angle on generated shapes with
// known creases, user-given edges, chains and corners.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "features/features.h"
#include "generate/generators.h"

using namespace dupin;

namespace {

FeatureCurves detect(const TriMesh& m, const FeatureOptions& opt = {}) {
  return detect_feature_curves(m, build_topology(m), opt);
}

// Total length of the feature edges.
double feature_length(const TriMesh& m, const FeatureCurves& fc) {
  const TriTopology t = build_topology(m);
  double len = 0;
  for (auto [a, b] : fc.edge_list(m, t)) len += (m.V[a] - m.V[b]).norm();
  return len;
}

}  // namespace

TEST(Features, ClosedCubeHasTwelveCreasesMeetingAtEightCorners) {
  const TriMesh m = make_box(1, 1, 1, 8, false);
  const FeatureCurves fc = detect(m);
  EXPECT_EQ(fc.num_corners, 8);
  EXPECT_EQ(fc.chains.size(), 12u);
  EXPECT_NEAR(feature_length(m, fc), 12.0, 1e-12);
  for (const auto& c : fc.chains) EXPECT_EQ(c.size(), 9u);  // 8 edges per cube edge
}

TEST(Features, OpenBoxCreasesEndOnTheBoundary) {
  const TriMesh m = make_box(2, 1, 1, 8, true);
  const FeatureCurves fc = detect(m);
  // Four bottom edges (2+1+2+1) and four vertical edges (1 each); the rim is the boundary.
  EXPECT_NEAR(feature_length(m, fc), 10.0, 1e-12);
  EXPECT_EQ(fc.chains.size(), 8u);
  EXPECT_EQ(fc.num_corners, 8);  // 4 bottom corners (valence 3), 4 on the rim
}

TEST(Features, FoldedPlateHasOneStraightChainAndAngleThreshold) {
  for (double angle : {30.0, 60.0, 90.0}) {
    const TriMesh m = make_folded_plate(1, 20, angle);
    FeatureOptions opt;
    opt.angle_deg = angle - 5;  // the fold is found just below its angle ...
    FeatureCurves fc = detect(m, opt);
    ASSERT_EQ(fc.chains.size(), 1u) << angle;
    EXPECT_EQ(fc.num_feature_edges, 20) << angle;
    for (int v : fc.chains[0]) EXPECT_EQ(m.V[v].x(), 0.0);
    opt.angle_deg = angle + 5;  // ... and not above it (the sides' own bending is small)
    EXPECT_TRUE(detect(m, opt).empty()) << angle;
  }
}

TEST(Features, FoldAtExactlyTheFeatureAngleIsFoundWholeByDefault) {
  // The 30° fold bends by 30° only where it crosses the plate's ridge (y = 0) and by 28.8° at its
  // ends (the sides' slope across it): the default 30° finds it, from end to end.
  for (int n : {20, 40}) {
    const TriMesh m = make_folded_plate(1, n, 30);
    const FeatureCurves fc = detect(m);
    ASSERT_EQ(fc.chains.size(), 1u) << n;
    EXPECT_EQ(fc.num_feature_edges, n) << n;
    EXPECT_NEAR(feature_length(m, fc), 2.0296, 1e-3) << n;  // the arc of z = 0.15 y² over [-1, 1]
  }
  // A fold of 29° is not one at 30°, however long.
  EXPECT_TRUE(detect(make_folded_plate(1, 40, 29)).empty());
}

TEST(Features, SmoothShapesHaveNone) {
  EXPECT_TRUE(detect(generate_shape("sphere")).empty());
  EXPECT_TRUE(detect(generate_shape("roof")).empty());
  GeneratorOptions fine;
  fine.resolution = 64;
  EXPECT_TRUE(detect(generate_shape("torus", fine)).empty());
}

TEST(Features, ShortChainsAreNoiseLongOnesStay) {
  // A raised vertex in a fine plate: the sharp edges around it form short chains (the ring
  // around it is 6 % of the diagonal): all dropped; the fold across the plate would stay.
  TriMesh m = make_folded_plate(1, 60, 2);
  int centre = -1;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (std::abs(m.V[v].x() - 0.5) < 1e-12 && std::abs(m.V[v].y()) < 1e-12) centre = v;
  ASSERT_GE(centre, 0);
  m.V[centre].z() += 0.03;
  const FeatureCurves fc = detect(m);
  EXPECT_GT(fc.num_dropped, 0);
  EXPECT_TRUE(fc.empty());
  FeatureOptions keep_all;
  keep_all.min_chain_length = 0;
  EXPECT_GT(detect(m, keep_all).valence[centre], 0);
}

TEST(Features, CreasesDenserThanTheCellsAreDropped) {
  // A corrugated plate: a fold every second grid column (spacing 0.1). Cells of 0.3 cannot follow
  // them, so detection gives way; cells of 0.01 can, and keep them.
  TriMesh m = make_folded_plate(1, 40, 1);
  for (auto& p : m.V) {
    const int i = int(std::lround((p.x() + 1) / 0.05));
    p.z() = 0.05 * std::abs(i % 4 - 2);
  }
  const TriTopology t = build_topology(m);
  FeatureOptions opt;
  opt.cell_size = 0.3;
  FeatureCurves fc = detect_feature_curves(m, t, opt);
  EXPECT_TRUE(fc.too_dense);
  EXPECT_TRUE(fc.empty());
  opt.cell_size = 0.01;
  fc = detect_feature_curves(m, t, opt);
  EXPECT_FALSE(fc.too_dense);
  EXPECT_EQ(fc.chains.size(), 19u);  // interior columns 2, 4, ..., 38
}

TEST(Features, ACoarseTorusIsSmoothNotCreased) {
  // 12 rings: the edges between them bend by 30.x degrees, as do their neighbours beside them.
  EXPECT_TRUE(detect(generate_shape("torus")).empty());
}

TEST(Features, UserEdgesAddToDetectionOrReplaceIt) {
  const TriMesh m = make_folded_plate(1, 20, 10);  // too shallow to detect at 30°
  const TriTopology t = build_topology(m);
  FeatureOptions opt;
  EXPECT_TRUE(detect(m, opt).empty());
  // The crease x = 0 as a user polyline of mesh edges.
  std::vector<int> column;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V[v].x() == 0.0) column.push_back(v);
  std::sort(column.begin(), column.end(), [&](int a, int b) { return m.V[a].y() < m.V[b].y(); });
  for (size_t i = 0; i + 1 < column.size(); ++i) opt.edges.push_back({column[i], column[i + 1]});
  opt.detect = false;
  const FeatureCurves fc = detect_feature_curves(m, t, opt);
  EXPECT_EQ(fc.num_given, int(column.size()) - 1);
  EXPECT_EQ(fc.num_detected, 0);
  ASSERT_EQ(fc.chains.size(), 1u);
  EXPECT_EQ(fc.chains[0].size(), column.size());
}

TEST(Features, AGivenPairThatIsNotAnEdgeIsNamed) {
  const TriMesh m = make_folded_plate(1, 8, 60);
  FeatureOptions opt;
  opt.edges = {{0, 1}, {0, 80}};
  try {
    detect(m, opt);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "feature_edges[1]");
  }
}

TEST(Features, FeatureAngleOutOfRangeIsRefused) {
  FeatureOptions opt;
  opt.angle_deg = 0;
  EXPECT_THROW(detect(make_box(1, 1, 1, 2, false), opt), InvalidInput);
}
