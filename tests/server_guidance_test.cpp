// Size guidance over HTTP: the new parameters are accepted, reach the pipeline and come back in
// the statistics; bad ones are 400s that name the field and the item.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "local_server.h"

using namespace dupin;
using json = nlohmann::json;

namespace {

class GuidanceServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new test::LocalServer(server::ServerConfig{}); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  // POSTs {"mesh", "params"} (the roof) and returns status and body.
  static std::pair<int, json> remesh(const json& params) {
    auto c = server_->client();
    const json body = {{"mesh", mesh_to_json(roof())}, {"params", params}};
    auto r = c.Post("/v1/remesh", body.dump(), "application/json");
    if (!r) return {-1, json()};
    return {r->status, json::parse(r->body, nullptr, false)};
  }
  static PolyMesh roof() { return to_poly_mesh(generate_shape("roof", {.resolution = 12})); }
  static int num_vertices() { return roof().num_vertices(); }

  static test::LocalServer* server_;
};
test::LocalServer* GuidanceServer::server_ = nullptr;

std::string field_of(const json& error_body) { return error_body["error"]["field"].get<std::string>(); }

}  // namespace

TEST_F(GuidanceServer, ParametersAreAcceptedAndReported) {
  const json attractor = {{"points", {{0, 0, 0}}}, {"radius", 1.0}, {"factor", 0.5}, {"falloff", "smooth"}};
  auto [status, j] = remesh({{"hex_size", 0.3},
                             {"attractors", {attractor}},
                             {"attractor_combine", "product"},
                             {"size_multiplier", std::vector<double>(num_vertices(), 1.0)},
                             {"max_panel_diameter", 0.25}});
  ASSERT_EQ(status, 200) << j.dump();
  const json& ps = j["statistics"]["panel_size"];
  EXPECT_GT(ps["diameter"]["median"].get<double>(), 0);
  EXPECT_LE(ps["diameter"]["p10"].get<double>(), ps["diameter"]["p90"].get<double>());
  EXPECT_LT(ps["size_multiplier"]["min"].get<double>(), 1.0);
  EXPECT_EQ(ps["faces_above_max"].get<int>(), int(ps["above_max"].size()));
  int flagged = 0;
  for (const auto& f : j["faces"]) flagged += f["outside_size_limits"].get<bool>();
  EXPECT_EQ(flagged, ps["faces_above_max"].get<int>());

  // /v1/info lists every new parameter.
  auto info = server_->client().Get("/v1/info");
  ASSERT_TRUE(info);
  const json params = json::parse(info->body)["params"];
  for (const char* name : {"size_field", "size_multiplier", "attractors", "attractor_combine", "max_panel_diameter",
                           "min_panel_diameter"})
    EXPECT_TRUE(params.contains(name)) << name;
}

TEST_F(GuidanceServer, BadValuesAre400sNamingTheItem) {
  const int nv = num_vertices();
  std::vector<double> field(nv, 0.2);
  field[3] = -1;
  std::vector<std::pair<json, std::string>> cases = {
      {{{"size_field", field}}, "params.size_field[3]"},
      {{{"size_field", std::vector<double>(nv - 1, 0.2)}}, "params.size_field"},
      {{{"size_multiplier", "1,1,x"}}, "params.size_multiplier[2]"},
      {{{"attractors", {{{"points", {{0, 0, 0}}}}}}}, "params.attractors[0].radius"},
      {{{"attractors", {{{"points", {{0, 0, 0}}}, {"radius", 1}, {"falloff", "cubic"}}}}}, "params.attractors[0].falloff"},
      {{{"attractors", {{{"points", {{0, 0}}}, {"radius", 1}}}}}, "params.attractors[0].points[0]"},
      {{{"attractors", {{{"points", {{0, 0, 0}}}, {"radius", 1}, {"factor", 0}}}}}, "params.attractors[0].factor"},
      {{{"attractors", {{{"points", {{0, 0, 0}}}, {"radius", 1}, {"weight", 2}}}}}, "params.attractors[0].weight"},
      {{{"attractor_combine", "max"}}, "params.attractor_combine"},
      {{{"max_panel_diameter", -1}}, "params.max_panel_diameter"},
      {{{"max_panel_diameter", 1}, {"min_panel_diameter", 2}}, "params.min_panel_diameter"},
  };
  for (const auto& [params, field_name] : cases) {
    auto [status, j] = remesh(params);
    EXPECT_EQ(status, 400) << params.dump();
    ASSERT_TRUE(j.is_object()) << params.dump();
    EXPECT_EQ(field_of(j), field_name) << params.dump() << " -> " << j.dump();
  }
}
