// The feature curves the output follows come back in PipelineResult::features.curves, as polylines
// of the validated input in model units: the open box's creases, none on a sphere.
#include <gtest/gtest.h>

#include <cmath>

#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

// The features stage runs before extraction; stopping there keeps the test short.
PipelineResult features_of(const TriMesh& m) {
  PipelineOptions opt;
  opt.stop_after = StopAfter::Extract;
  opt.compute_distance = false;
  return run_pipeline(to_poly_mesh(m), opt);
}

double total_length(const std::vector<std::vector<Vec3>>& curves) {
  double sum = 0;
  for (const auto& c : curves)
    for (size_t i = 1; i < c.size(); ++i) sum += (c[i] - c[i - 1]).norm();
  return sum;
}

}  // namespace

TEST(PipelineFeatureCurves, OpenBoxGivesItsEightCreases) {
  // 2 × 1 × 1, open top: the bottom's four edges (6) and the four vertical ones (4).
  const PipelineResult r = features_of(generate_shape("box", {.resolution = 16}));
  ASSERT_EQ(r.features.curves.size(), 8u);
  EXPECT_EQ(r.features.chains, 8);
  EXPECT_NEAR(total_length(r.features.curves), 10.0, 1e-9);
  for (const auto& c : r.features.curves) EXPECT_GE(c.size(), 2u);
}

TEST(PipelineFeatureCurves, SmoothSphereHasNone) {
  const PipelineResult r = features_of(generate_shape("sphere", {.resolution = 12}));
  ASSERT_GT(r.mesh.num_faces(), 0);
  EXPECT_EQ(r.features.chains, 0);
  EXPECT_TRUE(r.features.curves.empty());
}

TEST(PipelineFeatureCurves, CurvesAreInModelUnits) {
  // The same box a thousand times larger, and moved: the curves follow (the pipeline works in
  // normalised units inside).
  TriMesh big = generate_shape("box", {.resolution = 16});
  const TriMesh small = big;
  for (auto& p : big.V) p = 1000.0 * p + Vec3(5000, -300, 70);
  const PipelineResult a = features_of(small), b = features_of(big);
  ASSERT_EQ(a.features.curves.size(), 8u);
  ASSERT_EQ(b.features.curves.size(), a.features.curves.size());
  EXPECT_NEAR(total_length(b.features.curves), 10000.0, 1e-6);
  for (size_t c = 0; c < a.features.curves.size(); ++c) {
    ASSERT_EQ(b.features.curves[c].size(), a.features.curves[c].size());
    for (size_t i = 0; i < a.features.curves[c].size(); ++i)
      EXPECT_LT((b.features.curves[c][i] - (1000.0 * a.features.curves[c][i] + Vec3(5000, -300, 70))).norm(), 1e-6);
  }
}
