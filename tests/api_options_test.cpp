// The option table: defaults come from the structs, request parsing names the bad field.
#include <gtest/gtest.h>

#include "api.h"
#include "core/errors.h"

using namespace dupin;

TEST(ApiOptions, DefaultsMatchTheStructs) {
  PipelineOptions d;
  auto info = api::describe_options();
  EXPECT_EQ(info["a"]["default"].get<double>(), d.metric.a);
  EXPECT_EQ(info["lambda"]["default"].get<double>(), d.metric.lambda);
  EXPECT_EQ(info["delta_min"]["default"].get<double>(), d.curvature.delta_min);
  EXPECT_EQ(info["method"]["default"].get<std::string>(), "dupin");
  for (auto& s : api::option_specs()) EXPECT_FALSE(s.description.empty()) << s.name;
}

TEST(ApiOptions, ParsesTypedAndStringValues) {
  auto o = api::options_from_json({{"a", "7.5"}, {"reshape", "false"}, {"method", "tpi"}, {"target_faces", 300}});
  EXPECT_EQ(o.metric.a, 7.5);
  EXPECT_FALSE(o.reshape.enabled);
  EXPECT_EQ(o.method, Method::Tpi);
  EXPECT_EQ(o.target_faces, 300);
}

TEST(ApiOptions, ErrorsNameTheField) {
  auto field_of = [](const nlohmann::json& p) {
    try {
      api::options_from_json(p);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of({{"a", 1000}}), "params.a");
  EXPECT_EQ(field_of({{"a", "abc"}}), "params.a");
  EXPECT_EQ(field_of({{"nonsense", 1}}), "params.nonsense");
  EXPECT_EQ(field_of({{"method", "magic"}}), "params.method");
  EXPECT_EQ(field_of({{"target_faces", 2.5}}), "params.target_faces");
  EXPECT_EQ(field_of({{"reshape", "maybe"}}), "params.reshape");
  EXPECT_EQ(field_of(nlohmann::json::array()), "params");
}

TEST(ApiOptions, UnknownParameterListsTheKnownOnes) {
  try {
    api::options_from_json({{"hexsize", 1}});
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    for (auto& s : api::option_specs()) EXPECT_NE(msg.find(s.name), std::string::npos) << s.name;
  }
}

TEST(ApiResult, AnalysisOnlyWhenAsked) {
  PipelineResult r;
  r.analysis.face_class = {CurvatureClass::Elliptic};
  r.analysis.highly_curved = {0};
  r.analysis.k_min = {1};
  r.analysis.k_max = {2};
  r.analysis.d_min = {Vec3(1, 0, 0)};
  r.analysis.d_max = {Vec3(0, 1, 0)};
  EXPECT_FALSE(api::result_to_json(r, false).contains("analysis"));
  auto j = api::result_to_json(r, false, true);
  EXPECT_EQ(j["analysis"]["face_class"][0], "elliptic");
  EXPECT_EQ(j["analysis"]["d_max"][0][1], 1.0);
}

// Each face carries its distance to the input surface when it was measured, and only then.
TEST(ApiResult, PerFaceDistanceWhenMeasured) {
  PipelineResult r;
  r.face_type = {FaceType::HexConvex, FaceType::Pentagon};
  r.face_class = {CurvatureClass::Elliptic, CurvatureClass::Elliptic};
  r.planarity = {0.1, 0.2};
  EXPECT_FALSE(api::result_to_json(r, false)["faces"][0].contains("distance"));
  r.surface_distance = {0.03, 0.25};
  auto j = api::result_to_json(r, false);
  EXPECT_EQ(j["faces"][0]["distance"], 0.03);
  EXPECT_EQ(j["faces"][1]["distance"], 0.25);
}
