// The response's "features": {"curves"} carries PipelineResult::features.curves as [[[x, y, z], ...], ...].
#include <gtest/gtest.h>

#include "api.h"

using namespace dupin;

TEST(ApiFeatureCurves, CurvesAsPointArrays) {
  PipelineResult r;
  r.features.curves = {{Vec3(0, 0, 0), Vec3(2, 0, 0)}, {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 1)}};
  const nlohmann::json j = api::result_to_json(r, false);
  ASSERT_TRUE(j["features"]["curves"].is_array());
  ASSERT_EQ(j["features"]["curves"].size(), 2u);
  EXPECT_EQ(j["features"]["curves"][0][1], nlohmann::json({2.0, 0.0, 0.0}));
  EXPECT_EQ(j["features"]["curves"][1].size(), 3u);
  EXPECT_EQ(j["features"]["curves"][1][2][1], 1.0);
}

TEST(ApiFeatureCurves, EmptyArrayWithoutCurves) {
  const nlohmann::json j = api::result_to_json(PipelineResult{}, false);
  ASSERT_TRUE(j["features"]["curves"].is_array());
  EXPECT_TRUE(j["features"]["curves"].empty());
}
