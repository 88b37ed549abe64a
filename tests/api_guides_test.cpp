// The guide parameters through the request table: bad items are named by their index.
#include <gtest/gtest.h>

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

}  // namespace
