// The guide parameters through the request table: bad items are named by their index.
#include <gtest/gtest.h>

#include <cmath>

#include "api.h"
#include "core/errors.h"

using namespace dupin;
using namespace dupin::api;

namespace {

TEST(ApiGuides, BadGuideParametersNameTheItem) {
  auto field_of = [](const std::string& params) {
    try {
      (void)options_from_json(nlohmann::json::parse(params));
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field_of(R"({"guide_curves": [[[0, 0, 0], [1, 0]]]})"), "params.guide_curves[0][1]");
  EXPECT_EQ(field_of(R"({"guide_curves": [[[0, 0, 0]]]})"), "params.guide_curves[0]");
  EXPECT_EQ(field_of(R"({"orientation": [1, 0]})"), "params.orientation");
  EXPECT_EQ(field_of(R"({"guide_radius": -1})"), "params.guide_radius");
  EXPECT_EQ(field_of(R"({"guide_curves": [[[0, 0, 0], [1, 0, 0]]], "orientation": [0, 1, 0]})"), "accepted");
}

// orientation as an angle in plan (degrees from +X towards +Y, seen from +Z): the same request as
// the direction it names, exactly at multiples of 90°, from JSON and from text (query, CLI).
TEST(ApiGuides, OrientationAsAnAngleInPlan) {
  auto direction = [](const nlohmann::json& value) {
    return options_from_json({{"orientation", value}}).field.orientation;
  };
  EXPECT_EQ(direction(90), Vec3(0, 1, 0));
  EXPECT_EQ(direction("90"), Vec3(0, 1, 0));
  EXPECT_EQ(direction(nlohmann::json::array({90})), Vec3(0, 1, 0));
  EXPECT_EQ(direction(0), Vec3(1, 0, 0));
  EXPECT_EQ(direction(-90), Vec3(0, -1, 0));
  EXPECT_EQ(direction(540), Vec3(-1, 0, 0));
  const Vec3 thirty = direction("30");
  EXPECT_NEAR(thirty.x(), std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(thirty.y(), 0.5, 1e-15);
  EXPECT_EQ(thirty.z(), 0);
  EXPECT_EQ(direction("1, 0, 0"), Vec3(1, 0, 0)) << "the vector form as text still reads";
  try {
    (void)options_from_json({{"orientation", "north"}});
    FAIL() << "a word is neither form";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "params.orientation");
    EXPECT_NE(std::string(e.what()).find("angle in degrees"), std::string::npos) << e.what();
  }
}

}  // namespace
