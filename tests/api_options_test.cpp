// The option table: defaults come from the structs, request parsing names the bad field.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "api.h"
#include "core/errors.h"
#include "option_tables_util.h"
#include "request.h"

using namespace dupin;

namespace {

// The field of the InvalidInput that parsing `p` throws, or "no error".
std::string field_of(const nlohmann::json& p) {
  try {
    api::options_from_json(p);
  } catch (const InvalidInput& e) {
    return e.field();
  }
  return "no error";
}

const api::OptionSpec* spec_of(const std::string& name) {
  for (const auto& s : api::option_specs())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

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

// Each request parameter of every stage's table is an API option with that table's range: values
// just outside it are refused (as numbers and as query-string text), the default and a value
// inside are accepted, and the value lands in the table's member. No other numeric option exists.
TEST(ApiOptions, RangesAreTheStageTables) {
  std::set<std::string> params;
  option_tables::for_each_option([&](std::string_view stage, const auto& r, auto access) {
    if (r.use != OptionUse::Param) return;
    const std::string name = r.name;
    params.insert(name);
    const api::OptionSpec* s = spec_of(name);
    ASSERT_NE(s, nullptr) << stage << "." << name;
    EXPECT_EQ(s->type, r.integer ? "integer" : "number") << name;
    EXPECT_EQ(s->min, r.range.min) << name;
    EXPECT_EQ(s->max, r.range.max) << name;
    EXPECT_EQ(s->min_exclusive, r.range.min_open) << name;
    EXPECT_EQ(s->max_exclusive, r.range.max_open) << name;
    ASSERT_TRUE(std::isfinite(r.range.min) && std::isfinite(r.range.max)) << name << ": /v1/info needs both bounds";
    for (double x : option_tables::values_outside(r)) {
      EXPECT_EQ(field_of({{name, x}}), "params." + name) << x;
      EXPECT_EQ(field_of({{name, format_number(x)}}), "params." + name) << format_number(x);
    }
    EXPECT_EQ(field_of({{name, s->default_value}}), "no error") << name;
    double inside = 0.5 * (r.range.min + r.range.max);
    if (r.integer) inside = std::floor(inside);
    PipelineOptions o = api::options_from_json({{name, inside}});
    EXPECT_EQ(r.value(access(o)), inside) << name;
  });
  size_t numeric = 0;
  for (const auto& s : api::option_specs())
    if (s.type == "number" || s.type == "integer") {
      ++numeric;
      EXPECT_TRUE(params.count(s.name)) << s.name << " has no range table entry";
    }
  EXPECT_EQ(numeric, params.size());
}

// Only the parser's fields: an exclusive end is in /v1/info, and the message shows it.
TEST(ApiOptions, ExclusiveBoundsAreDescribed) {
  const auto info = api::describe_options();
  EXPECT_EQ(info["delta_min"]["max"], 0.9);
  EXPECT_EQ(info["delta_min"]["max_exclusive"], true);
  EXPECT_FALSE(info["a"].contains("max_exclusive"));
  try {
    api::options_from_json({{"sliver_fraction", 1}});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "params: sliver_fraction must be in [0, 1) (got 1)");
  }
}

TEST(ApiOptions, UmbilicAnisotropyAndSliverFractionRanges) {
  EXPECT_EQ(field_of({{"umbilic_anisotropy", 1.5}}), "params.umbilic_anisotropy");
  EXPECT_EQ(field_of({{"umbilic_anisotropy", -0.1}}), "params.umbilic_anisotropy");
  EXPECT_EQ(field_of({{"umbilic_anisotropy", 1}}), "no error");
  EXPECT_EQ(field_of({{"sliver_fraction", "0.995"}}), "no error");
  EXPECT_EQ(field_of({{"sliver_fraction", -0.5}}), "params.sliver_fraction");
}

TEST(ApiOptions, FairnessWeightNamesItself) {
  EXPECT_EQ(field_of({{"fairness_weight", -1}}), "params.fairness_weight");
  EXPECT_EQ(field_of({{"closeness_weight", 0}}), "params.closeness_weight");  // singular system
  EXPECT_EQ(field_of({{"closeness_weight", 0}, {"fixed_vertices", {3}}}), "no error");
}

// One parser for the JSON body, the query string and the CLI; a bad item is named by position.
TEST(ApiOptions, FixedVerticesFromEveryChannel) {
  EXPECT_EQ(api::options_from_json({{"fixed_vertices", {4, 0, 7}}}).planarize.fixed_vertices, (std::vector<int>{4, 0, 7}));
  EXPECT_EQ(api::options_from_json({{"fixed_vertices", " 3, 4,,5,"}}).planarize.fixed_vertices, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(api::options_from_json({{"fixed_vertices", ""}}).planarize.fixed_vertices.empty());
  EXPECT_EQ(field_of({{"fixed_vertices", {0, 2147483648LL}}}), "params.fixed_vertices[1]");
  EXPECT_EQ(field_of({{"fixed_vertices", {0, 1, -1}}}), "params.fixed_vertices[2]");
  EXPECT_EQ(field_of({{"fixed_vertices", {0, 1.5}}}), "params.fixed_vertices[1]");
  EXPECT_EQ(field_of({{"fixed_vertices", {"1"}}}), "params.fixed_vertices[0]");
  EXPECT_EQ(field_of({{"fixed_vertices", "1,x"}}), "params.fixed_vertices[1]");
  EXPECT_EQ(field_of({{"fixed_vertices", "1,,0x10"}}), "params.fixed_vertices[2]");
  EXPECT_EQ(field_of({{"fixed_vertices", 5}}), "params.fixed_vertices");
  const auto query = api::params_from_query({{"fixed_vertices", "1,,99999999999"}});
  EXPECT_EQ(field_of(query), "params.fixed_vertices[2]");
  EXPECT_EQ(api::options_from_json(api::params_from_query({{"fixed_vertices", "2,9"}})).planarize.fixed_vertices,
            (std::vector<int>{2, 9}));
  try {
    api::parse_vertex_list("7,-2", "fixed_vertices");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "params: fixed_vertices[1] must be a vertex index in [0, 2147483647] (got '-2')");
  }
}

// The per-request deadline: the smallest value accepted is the one /v1/info advertises.
TEST(ApiOptions, TimeoutHasOneMinimum) {
  api::RemeshRequest r;
  EXPECT_NO_THROW(api::apply_params(r, {{"timeout_s", api::kMinTimeoutS}}));
  EXPECT_EQ(r.timeout_s, api::kMinTimeoutS);
  for (const nlohmann::json& bad : {nlohmann::json(0.5 * api::kMinTimeoutS), nlohmann::json(0), nlohmann::json("-1")}) {
    try {
      api::apply_params(r, {{"timeout_s", bad}});
      ADD_FAILURE() << bad.dump() << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), "params.timeout_s");
    }
  }
}

// feature_edges / feature_polylines: a JSON array in a body, its JSON text in a query string or a
// CLI flag; the first bad item is named by its indices.
TEST(ApiOptions, FeatureCurvesParseOrNameTheBadItem) {
  using nlohmann::json;
  PipelineOptions o = api::options_from_json(
      {{"feature_edges", {{0, 1}, {2, 3}}}, {"feature_polylines", {{{0, 0, 0}, {1, 0, 0.5}}, {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}}}}});
  ASSERT_EQ(o.features.edges.size(), 2u);
  EXPECT_EQ(o.features.edges[1], (std::array<int, 2>{2, 3}));
  ASSERT_EQ(o.feature_polylines.size(), 2u);
  EXPECT_EQ(o.feature_polylines[0][1], Vec3(1, 0, 0.5));
  EXPECT_EQ(o.feature_polylines[1].size(), 3u);
  o = api::options_from_json({{"feature_edges", "[[4, 5]]"}, {"feature_polylines", "[[[0,0,0],[1,1,1]]]"}});
  EXPECT_EQ(o.features.edges.size(), 1u);
  EXPECT_EQ(o.feature_polylines.size(), 1u);
  EXPECT_EQ(field_of({{"feature_edges", {{0, 1}, {2}}}}), "params.feature_edges[1]");
  EXPECT_EQ(field_of({{"feature_edges", {{0, -1}}}}), "params.feature_edges[0]");
  EXPECT_EQ(field_of({{"feature_edges", {{0, 1.5}}}}), "params.feature_edges[0]");
  EXPECT_EQ(field_of({{"feature_edges", "[[0, 1]"}}), "params.feature_edges");
  EXPECT_EQ(field_of({{"feature_edges", 3}}), "params.feature_edges");
  EXPECT_EQ(field_of({{"feature_polylines", {{{0, 0, 0}, {1, 0}}}}}), "params.feature_polylines[0][1]");
  EXPECT_EQ(field_of({{"feature_polylines", {{{0, 0, 0}, {1, 0, "x"}}}}}), "params.feature_polylines[0][1]");
  EXPECT_EQ(field_of({{"feature_polylines", {{{0, 0, 0}, {1, 1, 1}}, {{0, 0, 0}}}}}), "params.feature_polylines[1]");
  EXPECT_EQ(field_of({{"feature_polylines", "[[[0,0,0],[1,1,1e999]]]"}}), "params.feature_polylines");
  const json info = api::describe_options();
  for (const char* name : {"feature_edges", "feature_polylines"}) {
    EXPECT_EQ(info[name]["type"], "array") << name;
    EXPECT_EQ(info[name]["default"], json::array()) << name;
  }
}
