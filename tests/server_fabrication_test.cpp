// The fabrication stage over HTTP: include=fabrication adds panels, nodes, beams and panel types
// to the JSON result (and nothing changes without it); Accept: image/svg+xml or application/dxf
// answers with the cut sheets; /v1/info describes include and the stage's parameters.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "local_server.h"

using namespace dupin;
using nlohmann::json;

namespace {

class ServerFabrication : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { srv_ = new test::LocalServer(server::ServerConfig{}); }
  static void TearDownTestSuite() {
    delete srv_;
    srv_ = nullptr;
  }
  // TPI of a small sphere: fast, one face per input vertex.
  static std::string body(const json& extra = json::object()) {
    json params = {{"method", "tpi"}, {"compute_distance", false}};
    params.update(extra);
    return json{{"mesh", mesh_to_json(to_poly_mesh(generate_shape("sphere", {.resolution = 8})))}, {"params", params}}.dump();
  }
  static httplib::Result post(const std::string& b, const httplib::Headers& h = {}, const std::string& path = "/v1/remesh") {
    auto c = srv_->client();
    return c.Post(path.c_str(), h, b, "application/json");
  }
  static size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
  }
  static inline test::LocalServer* srv_ = nullptr;
};

TEST_F(ServerFabrication, IncludeFabricationAddsPanelsNodesBeams) {
  auto r = post(body({{"include", "fabrication"}, {"congruence_tolerance", 1e-3}}));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  const json j = json::parse(r->body);
  const size_t faces = j["mesh"]["faces"].size();
  ASSERT_EQ(j["panels"].size(), faces);
  EXPECT_EQ(j["nodes"].size(), j["mesh"]["vertices"].size());
  EXPECT_EQ(j["beams"].size(), faces + j["mesh"]["vertices"].size() - 2);  // closed sphere: E = V + F − 2
  for (const json& p : j["panels"]) {
    EXPECT_EQ(p["outline"].size(), p["vertices"].size());
    EXPECT_EQ(p["inner_angles"].size(), p["vertices"].size());
    EXPECT_GT(p["area"].get<double>(), 0);
    EXPECT_TRUE(p["face_type"].is_string());
    EXPECT_TRUE(p["sheet"].is_number_integer());
    EXPECT_LT(p["type"].get<int>(), int(j["panel_types"].size()));
  }
  for (const json& b : j["beams"]) EXPECT_TRUE(b["dihedral_angle"].is_number());  // closed: no boundary
  EXPECT_EQ(j["fabrication"]["statistics"]["congruence_tolerance"], 1e-3);
  EXPECT_EQ(j["fabrication"]["statistics"]["panel_types"], j["panel_types"].size());
  EXPECT_TRUE(j["times"].contains("fabricate"));
}

TEST_F(ServerFabrication, OffByDefaultAndFromTheQueryString) {
  auto plain = post(body());
  ASSERT_TRUE(plain && plain->status == 200);
  const json j = json::parse(plain->body);
  for (const char* k : {"panels", "nodes", "beams", "panel_types", "fabrication"}) EXPECT_FALSE(j.contains(k)) << k;
  EXPECT_FALSE(j["times"].contains("fabricate"));
  auto q = post(body(), {}, "/v1/remesh?include=fabrication");
  ASSERT_TRUE(q && q->status == 200) << (q ? q->body.substr(0, 300) : "");
  EXPECT_EQ(json::parse(q->body)["panels"].size(), j["mesh"]["faces"].size());
}

TEST_F(ServerFabrication, UnknownIncludeIs400NamingIt) {
  auto r = post(body({{"include", "fabrication,everything"}}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(json::parse(r->body)["error"]["field"], "params.include") << r->body;
  auto bad = post(body({{"joint_width", -1}}));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(json::parse(bad->body)["error"]["field"], "params.joint_width") << bad->body;
}

TEST_F(ServerFabrication, AcceptSvgReturnsTheCutSheets) {
  auto r = post(body(), {{"Accept", "image/svg+xml"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_EQ(r->body.rfind("<?xml", 0), 0u);
  const size_t faces = std::stoul(r->get_header_value("X-Dupin-Faces"));
  EXPECT_EQ(count(r->body, "<polygon "), faces);
  EXPECT_EQ(count(r->body, "<g id=\"sheet-"), std::stoul(r->get_header_value("X-Dupin-Sheets")));
  EXPECT_GE(std::stoi(r->get_header_value("X-Dupin-Panel-Types")), 1);
}

TEST_F(ServerFabrication, AcceptDxfReturnsTheCutSheets) {
  auto r = post(body({{"sheet_width", 2.0}}), {{"Accept", "application/dxf"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 300);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/dxf");
  EXPECT_NE(r->body.find("AC1009"), std::string::npos);
  const size_t faces = std::stoul(r->get_header_value("X-Dupin-Faces")), sheets = std::stoul(r->get_header_value("X-Dupin-Sheets"));
  EXPECT_EQ(count(r->body, "\nPOLYLINE\n"), faces + sheets);
  EXPECT_EQ(count(r->body, "\nTEXT\n"), faces);
}

TEST_F(ServerFabrication, InfoDescribesIncludeAndTheStageParameters) {
  auto c = srv_->client();
  auto r = c.Get("/v1/info");
  ASSERT_TRUE(r && r->status == 200);
  const json j = json::parse(r->body);
  EXPECT_EQ(j["params"]["include"]["choices"], json::array({"fabrication"}));
  for (const char* k : {"congruence_tolerance", "length_tolerance", "sheet_width", "sheet_height", "sheet_spacing", "joint_width"})
    EXPECT_EQ(j["params"][k]["default"], 0.0) << k;
  const auto& formats = j["formats"]["response"];
  EXPECT_NE(std::find(formats.begin(), formats.end(), "image/svg+xml"), formats.end());
  EXPECT_NE(std::find(formats.begin(), formats.end(), "application/dxf"), formats.end());
}

}  // namespace
