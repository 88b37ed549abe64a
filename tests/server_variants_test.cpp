// Layout alternatives over HTTP: variants=N answers the first layout at the top level as before
// and all N under "variants", each with its seed, mesh and statistics; a bad count is a 400 naming
// params.variants; N variants are N runs in the memory estimate and share the output limit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "local_server.h"
#include "memory_estimate.h"
#include "request_size.h"

using namespace dupin;
using json = nlohmann::json;

namespace {

class VariantsServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new test::LocalServer(server::ServerConfig{}); }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  // POSTs {"mesh", "params"} (a flat plate) and returns status and body.
  static std::pair<int, json> remesh(const json& params, const std::string& accept = "application/json",
                                     const std::string& shape = "plate") {
    auto c = server_->client();
    const json body = {{"mesh", mesh_to_json(shape_mesh(shape))}, {"params", params}};
    auto r = c.Post("/v1/remesh", {{"Accept", accept}}, body.dump(), "application/json");
    if (!r) return {-1, json()};
    return {r->status, json::parse(r->body, nullptr, false)};
  }

  static PolyMesh shape_mesh(const std::string& shape) { return to_poly_mesh(generate_shape(shape, {.resolution = 12})); }

  static test::LocalServer* server_;
};
test::LocalServer* VariantsServer::server_ = nullptr;

}  // namespace

TEST_F(VariantsServer, ThreeVariantsEachWithSeedMeshAndStatistics) {
  auto [plain_status, plain] = remesh(json::object());
  ASSERT_EQ(plain_status, 200) << plain.dump().substr(0, 300);
  EXPECT_FALSE(plain.contains("variants")) << "one layout: the answer as it always was";

  auto [status, j] = remesh({{"variants", 3}});
  ASSERT_EQ(status, 200) << j.dump().substr(0, 300);
  EXPECT_EQ(j["mesh"], plain["mesh"]) << "the first layout stays at the top level";
  ASSERT_TRUE(j["variants"].is_array());
  ASSERT_EQ(j["variants"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const json& v = j["variants"][i];
    EXPECT_EQ(v["seed"], int(i));
    ASSERT_TRUE(v["mesh"]["faces"].is_array());
    EXPECT_EQ(v["faces"].size(), v["mesh"]["faces"].size());
    EXPECT_EQ(v["statistics"]["flatness"]["faces_above_tolerance"], 0);
    EXPECT_GT(v["statistics"]["structure"]["num_faces"].get<int>(), 0);
    EXPECT_TRUE(v["warnings"].is_array());
  }
  EXPECT_EQ(j["variants"][0]["mesh"], j["mesh"]);
  EXPECT_NE(j["variants"][1]["mesh"], j["variants"][0]["mesh"]);
  EXPECT_NE(j["variants"][2]["mesh"], j["variants"][1]["mesh"]);

  // variant_seed picks the first seed: the same layouts again, one on.
  auto [shifted_status, shifted] = remesh({{"variants", "2"}, {"variant_seed", 1}});
  ASSERT_EQ(shifted_status, 200);
  EXPECT_EQ(shifted["variants"][0]["seed"], 1);
  EXPECT_EQ(shifted["mesh"], j["variants"][1]["mesh"]);
  EXPECT_EQ(shifted["variants"][1]["mesh"], j["variants"][2]["mesh"]);
}

TEST_F(VariantsServer, OutOfRangeCountsAre400sNamingTheParameter) {
  for (const json& bad : {json(0), json(9), json(-1), json("x"), json(2.5), json(true)}) {
    auto [status, j] = remesh({{"variants", bad}});
    EXPECT_EQ(status, 400) << bad;
    EXPECT_EQ(j["error"]["field"], "params.variants") << bad;
    EXPECT_NE(j["error"]["message"].get<std::string>().find("[1, 8]"), std::string::npos) << j.dump();
  }
  auto [seed_status, seed] = remesh({{"variants", 2}, {"variant_seed", kMaxVariantSeed}});
  EXPECT_EQ(seed_status, 400);
  EXPECT_EQ(seed["error"]["field"], "params.variant_seed");
  // A mesh file holds one layout.
  auto [obj_status, obj] = remesh({{"variants", 2}}, "model/obj");
  EXPECT_EQ(obj_status, 400);
  EXPECT_EQ(obj["error"]["field"], "params.variants");

  auto info = server_->client().Get("/v1/info");
  ASSERT_TRUE(info);
  const json params = json::parse(info->body)["params"];
  EXPECT_EQ(params["variants"]["max"], 8);
  EXPECT_EQ(params["variants"]["default"], 1);
  EXPECT_EQ(params["variant_seed"]["default"], 0);
}

TEST(ServerVariantsEstimate, EachVariantCountsItsOutput) {
  api::RemeshRequest one;
  one.mesh = to_poly_mesh(generate_shape("plate", {.resolution = 12}));
  api::RemeshRequest eight = one;
  eight.variants = 8;
  const api::RequestSize a = api::estimate_request_size(one), b = api::estimate_request_size(eight);
  EXPECT_EQ(b.triangles, a.triangles);
  EXPECT_EQ(b.output_faces, 8 * a.output_faces);
  EXPECT_GT(server::pipeline_estimate(eight), server::pipeline_estimate(one));
}

// A small request cannot multiply its output past the server's limit: the variants share it.
TEST(ServerVariantsLimit, TheVariantsShareTheOutputLimit) {
  server::ServerConfig cfg;
  cfg.max_output_faces = 100;
  test::LocalServer srv(cfg);
  const json mesh = mesh_to_json(to_poly_mesh(generate_shape("plate", {.resolution = 12})));
  auto status = [&](const json& params) {
    auto r = srv.client().Post("/v1/remesh", json{{"mesh", mesh}, {"params", params}}.dump(), "application/json");
    return r ? r->status : -1;
  };
  EXPECT_EQ(status({{"target_faces", 60}}), 200);
  EXPECT_EQ(status({{"target_faces", 60}, {"variants", 2}}), 422);
  EXPECT_EQ(status({{"target_faces", 40}, {"variants", 2}}), 200);
}

// A progress stream's last line carries the same variants as the JSON answer.
TEST_F(VariantsServer, AProgressStreamEndsWithTheVariants) {
  auto c = server_->client();
  const json body = {{"mesh", mesh_to_json(shape_mesh("plate"))}, {"params", {{"variants", 2}}}};
  auto r = c.Post("/v1/remesh", {{"Accept", "application/x-ndjson"}}, body.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const std::string last = r->body.substr(r->body.rfind('\n', r->body.size() - 2) + 1);
  const json j = json::parse(last);
  EXPECT_EQ(j["event"], "result");
  ASSERT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][1]["seed"], 1);
}

// Where nothing is left to vary the repeated layout is named, not returned silently; the plate's
// differ. The monkey saddle's one singularity pins the lattice and its curvature the direction,
// and seeds 1 and 2 round its few integer unknowns alike.
TEST_F(VariantsServer, ARepeatedLayoutIsNamedInTheWarnings) {
  auto has = [](const json& warnings, const std::string& text) {
    for (const auto& w : warnings)
      if (w.get<std::string>().find(text) != std::string::npos) return true;
    return false;
  };
  auto [status, saddle] = remesh({{"variants", 2}, {"variant_seed", 1}}, "application/json", "monkey_saddle");
  ASSERT_EQ(status, 200) << saddle.dump().substr(0, 300);
  ASSERT_EQ(saddle["variants"][1]["mesh"], saddle["variants"][0]["mesh"]) << "the saddle was expected to repeat";
  EXPECT_TRUE(has(saddle["variants"][1]["warnings"], "seed 2 gives the same layout as seed 1"));
  EXPECT_TRUE(has(saddle["warnings"], "repeat an earlier layout"));
  auto [plate_status, plate] = remesh({{"variants", 3}});
  ASSERT_EQ(plate_status, 200);
  EXPECT_FALSE(has(plate["warnings"], "repeat an earlier layout"));
}
