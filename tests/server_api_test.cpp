// dupin-server end to end, in process on an ephemeral loopback port: every endpoint, every error
// status with a real bad request, gzip, Hops, saturation, deadline, disconnect, drain, and the
// server checked against api/openapi.yaml.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <set>
#include <thread>

#include "api.h"
#include "generate/generators.h"
#include "gzip.h"
#include "hops.h"
#include "io/mesh_io.h"
#include "metrics.h"
#include "option_tables_util.h"
#include "server.h"
#include "server_test_util.h"
// After Eigen: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

using namespace dupin;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

PolyMesh sphere(int resolution = 16) {
  TriMesh t = generate_shape("sphere", {.resolution = resolution});
  PolyMesh p;
  p.V = t.V;
  for (auto& f : t.F) p.F.push_back({f[0], f[1], f[2]});
  return p;
}

json remesh_body(const PolyMesh& m, json params) { return {{"mesh", mesh_to_json(m)}, {"params", params}}; }

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server::ServerConfig cfg;
    cfg.host = "127.0.0.1";
    cfg.port = 0;
    cfg.workers = 2;
    cfg.queue = 2;
    cfg.max_body_mb = 1;
    cfg.max_decompressed_mb = 4;
    cfg.max_faces = 100000;
    cfg.timeout_s = 60;
    cfg.log_format = "none";
    cfg.test_hooks = true;
    srv_ = new server::Server(cfg);
    port_ = srv_->start();
  }
  static void TearDownTestSuite() {
    delete srv_;
    srv_ = nullptr;
  }
  void TearDown() override {
    srv_->set_test_hook({});
    // The server keeps serving after whatever the test did.
    auto c = client();
    auto r = c.Get("/livez");
    ASSERT_TRUE(r) << "server stopped answering";
    EXPECT_EQ(r->status, 200);
  }

  static httplib::Client client() {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }
  static json post_json(const std::string& path, const json& body, int expect_status) {
    auto c = client();
    auto r = c.Post(path.c_str(), body.dump(), "application/json");
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, expect_status) << r->body.substr(0, 400);
    return json::parse(r->body, nullptr, false);
  }
  static std::string metrics_text() {
    auto c = client();
    auto r = c.Get("/metrics");
    EXPECT_TRUE(r && r->status == 200);
    return r ? r->body : "";
  }
  static void expect_error(const json& j, const std::string& code, const std::string& field_part) {
    ASSERT_TRUE(j.contains("error")) << j.dump();
    EXPECT_EQ(j["error"]["code"], code) << j.dump();
    ASSERT_TRUE(j["error"]["message"].is_string());
    if (!field_part.empty()) {
      ASSERT_TRUE(j["error"]["field"].is_string()) << j.dump();
      EXPECT_NE(j["error"]["field"].get<std::string>().find(field_part), std::string::npos) << j.dump();
    }
  }

  static server::Server* srv_;
  static int port_;
};
server::Server* ServerTest::srv_ = nullptr;
int ServerTest::port_ = 0;

// The TPI dual of a closed triangle mesh: one face per input vertex, one vertex per triangle,
// each face in its vertex's tangent plane.
void expect_tpi_dual(const json& j, const PolyMesh& in) {
  ASSERT_TRUE(j.contains("mesh")) << j.dump().substr(0, 400);
  EXPECT_EQ(j["mesh"]["faces"].size(), in.V.size());
  EXPECT_EQ(j["mesh"]["vertices"].size(), in.F.size());
  ASSERT_EQ(j["faces"].size(), j["mesh"]["faces"].size());
  for (auto& f : j["faces"]) EXPECT_LT(f["planarity"].get<double>(), 1e-3);
  EXPECT_TRUE(j["times"].contains("tpi"));
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_TRUE(j["statistics"].is_object());
}

TEST_F(ServerTest, RemeshJsonTpiOnSphere) {
  PolyMesh m = sphere();
  json j = post_json("/v1/remesh", remesh_body(m, {{"method", "tpi"}}), 200);
  expect_tpi_dual(j, m);
}

TEST_F(ServerTest, RemeshRawObjWithQueryParams) {
  PolyMesh m = sphere();
  auto c = client();
  auto r = c.Post("/v1/remesh?method=tpi&compute_distance=false", write_mesh_to_memory(m, MeshFormat::Obj), "model/obj");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  expect_tpi_dual(json::parse(r->body), m);
}

TEST_F(ServerTest, AcceptObjReturnsMeshWithHeaders) {
  PolyMesh m = sphere();
  auto c = client();
  httplib::Headers h = {{"Accept", "model/obj"}};
  auto r = c.Post("/v1/remesh", h, remesh_body(m, {{"method", "tpi"}}).dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 400);
  EXPECT_EQ(r->get_header_value("Content-Type"), "model/obj");
  PolyMesh out = read_mesh_from_memory(r->body, MeshFormat::Obj);
  EXPECT_EQ(out.num_faces(), std::stoi(r->get_header_value("X-Dupin-Faces")));
  EXPECT_EQ(out.num_vertices(), std::stoi(r->get_header_value("X-Dupin-Vertices")));
  EXPECT_EQ(out.num_faces(), m.num_vertices());
  EXPECT_LT(std::stod(r->get_header_value("X-Dupin-Planarity-Max")), 1e-3);
  const json stats = json::parse(r->get_header_value("X-Dupin-Statistics"));
  EXPECT_TRUE(stats.is_object());
  // The headers read the pipeline's statistics, not a recomputation.
  EXPECT_EQ(r->get_header_value("X-Dupin-Planarity-Mean"), std::to_string(stats["planarity_mean"].get<double>()));
  EXPECT_EQ(r->get_header_value("X-Dupin-Planarity-Max"), std::to_string(stats["planarity_max"].get<double>()));
}

TEST_F(ServerTest, GzipRequestAndResponse) {
  PolyMesh m = sphere();
  std::string body = remesh_body(m, {{"method", "tpi"}}).dump();
  auto c = client();
  c.set_decompress(false);  // look at the bytes as sent
  httplib::Headers h = {{"Content-Encoding", "gzip"}, {"Accept-Encoding", "gzip"}};
  std::string gz = server::gzip_compress(body);
  ASSERT_LT(gz.size(), body.size());
  auto r = c.Post("/v1/remesh", h, gz, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body.substr(0, 200);
  EXPECT_EQ(r->get_header_value("Content-Encoding"), "gzip");
  expect_tpi_dual(json::parse(server::gzip_decompress(r->body, 1 << 28)), m);

  // OBJ answers are compressed by the server itself (httplib compresses only text and JSON).
  httplib::Headers h2 = {{"Content-Encoding", "gzip"}, {"Accept-Encoding", "gzip"}, {"Accept", "model/obj"}};
  auto r2 = c.Post("/v1/remesh", h2, gz, "application/json");
  ASSERT_TRUE(r2);
  ASSERT_EQ(r2->status, 200);
  EXPECT_EQ(r2->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(read_mesh_from_memory(server::gzip_decompress(r2->body, 1 << 28), MeshFormat::Obj).num_faces(), m.num_vertices());

  // Corrupt gzip → 400, not 500.
  auto r3 = c.Post("/v1/remesh", h, std::string("\x1f\x8b\x08\x00garbage-garbage", 19), "application/json");
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->status, 400);
  // A gzip bomb above the inflated limit (4 MB here) → 413.
  std::string zeros(8 << 20, ' ');
  auto r4 = c.Post("/v1/remesh", h, server::gzip_compress(zeros), "application/json");
  ASSERT_TRUE(r4);
  EXPECT_EQ(r4->status, 413);
}

TEST_F(ServerTest, InfoListsEveryParamAndLimits) {
  auto c = client();
  auto r = c.Get("/v1/info");
  ASSERT_TRUE(r && r->status == 200);
  json j = json::parse(r->body);
  for (auto& s : api::option_specs()) {
    ASSERT_TRUE(j["params"].contains(s.name)) << s.name;
    EXPECT_EQ(j["params"][s.name]["default"], s.default_value) << s.name;
    EXPECT_EQ(j["params"][s.name]["description"], s.description);
  }
  EXPECT_TRUE(j["params"].contains("timeout_s"));
  EXPECT_EQ(j["limits"]["max_faces"], 100000);
  EXPECT_EQ(j["limits"]["max_body_bytes"], 1 << 20);
  EXPECT_EQ(j["limits"]["workers"], 2);
  EXPECT_FALSE(j["version"].get<std::string>().empty());
}

// GET /v1/info states each request parameter's range as the stage's table has it.
TEST_F(ServerTest, InfoRangesAreTheStageTables) {
  auto c = client();
  auto r = c.Get("/v1/info");
  ASSERT_TRUE(r && r->status == 200);
  const json params = json::parse(r->body)["params"];
  int described = 0;
  option_tables::for_each_option([&](std::string_view stage, const auto& o, auto) {
    if (o.use != OptionUse::Param) return;
    ASSERT_TRUE(params.contains(o.name)) << stage << "." << o.name;
    const json& p = params[o.name];
    EXPECT_EQ(p["min"].get<double>(), o.range.min) << o.name;
    EXPECT_EQ(p["max"].get<double>(), o.range.max) << o.name;
    EXPECT_EQ(p.value("min_exclusive", false), o.range.min_open) << o.name;
    EXPECT_EQ(p.value("max_exclusive", false), o.range.max_open) << o.name;
    EXPECT_EQ(p["type"], o.integer ? "integer" : "number") << o.name;
    ++described;
  });
  EXPECT_GT(described, 20);
}

// fixed_vertices: one parser for the body and the query string; the bad item is named by index.
TEST_F(ServerTest, BadFixedVertexIs400NamingItsIndex) {
  json j = post_json("/v1/remesh", remesh_body(sphere(8), {{"fixed_vertices", {0, 5, -1}}}), 400);
  expect_error(j, "invalid_input", "");
  EXPECT_EQ(j["error"]["field"], "params.fixed_vertices[2]");
  auto c = client();
  auto r = c.Post("/v1/remesh?fixed_vertices=1,x", write_mesh_to_memory(sphere(8), MeshFormat::Obj), "model/obj");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  j = json::parse(r->body);
  expect_error(j, "invalid_input", "");
  EXPECT_EQ(j["error"]["field"], "params.fixed_vertices[1]");
}

// feature_edges must be edges of the welded input, feature_polylines' points near its surface:
// else 400 naming the item. A good polyline is counted in statistics.features.
TEST_F(ServerTest, FeatureCurvesAre400NamingTheBadItemOrCounted) {
  const PolyMesh m = sphere(8);
  json j = post_json("/v1/remesh", remesh_body(m, {{"feature_edges", {m.F[0][0], m.F[0][1]}}}), 400);
  expect_error(j, "invalid_input", "params.feature_edges");  // not a pair
  int far = 0;  // a vertex not adjacent to vertex 0
  for (int v = 1; v < m.num_vertices() && !far; ++v)
    if ((m.V[v] - m.V[0]).norm() > 1.5) far = v;
  j = post_json("/v1/remesh", remesh_body(m, {{"feature_edges", {{m.F[0][0], m.F[0][1]}, {0, far}}}}), 400);
  expect_error(j, "invalid_input", "");
  EXPECT_EQ(j["error"]["field"], "params.feature_edges[1]");
  const Vec3 a = m.V[m.F[0][0]], b = m.V[m.F[0][1]];
  j = post_json("/v1/remesh",
                remesh_body(m, {{"feature_polylines", {{{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, {0, 0, 5}}}}}), 400);
  expect_error(j, "invalid_input", "");
  EXPECT_EQ(j["error"]["field"], "params.feature_polylines[0][2]");
  auto c = client();
  auto r = c.Post("/v1/remesh?feature_polylines=[[[0,0,0],[1,1]]]", write_mesh_to_memory(m, MeshFormat::Obj), "model/obj");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(json::parse(r->body)["error"]["field"], "params.feature_polylines[0][1]");
  const PolyMesh big = sphere();
  const Vec3 p = big.V[big.F[0][0]];  // to the opposite side, over the sphere
  j = post_json("/v1/remesh",
                remesh_body(big, {{"detect_features", false},
                                {"feature_edges", {{big.F[0][0], big.F[0][1]}}},
                                {"feature_polylines", {{{p.x(), p.y(), p.z()}, {-p.x(), -p.y(), p.z()}}}}}),
                200);
  EXPECT_EQ(j["statistics"]["features"]["given_polylines"], 1);
  EXPECT_GE(j["statistics"]["features"]["given_edges"], 1);
  EXPECT_TRUE(j["statistics"]["boundary_cells"].contains("distinct_shapes"));
}

TEST_F(ServerTest, MalformedJsonIs400WithField) {
  auto c = client();
  auto r = c.Post("/v1/remesh", "{\"mesh\": [1, 2", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  expect_error(json::parse(r->body), "invalid_input", "body");
  json j = post_json("/v1/remesh", {{"params", json::object()}}, 400);
  expect_error(j, "invalid_input", "mesh");
  j = post_json("/v1/remesh", {{"mesh", {{"vertices", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {"faces", {{0, 1, 7}}}}}}, 400);
  EXPECT_EQ(j["error"]["code"], "invalid_input") << j.dump();
}

TEST_F(ServerTest, UnknownParamIs400NamingIt) {
  json j = post_json("/v1/remesh", remesh_body(sphere(8), {{"hex_sise", 1}}), 400);
  expect_error(j, "invalid_input", "params.hex_sise");
  auto c = client();
  auto r = c.Post("/v1/remesh?bogus=1", write_mesh_to_memory(sphere(8), MeshFormat::Obj), "model/obj");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  expect_error(json::parse(r->body), "invalid_input", "params.bogus");
  j = post_json("/v1/remesh", remesh_body(sphere(8), {{"a", 1000}}), 400);
  expect_error(j, "invalid_input", "params.a");
  // Test hooks are params like any other: unknown on a server without --test-hooks (checked in
  // DrainFinishesInFlight's server).
}

TEST_F(ServerTest, WrongContentTypeIs415) {
  auto c = client();
  auto r = c.Post("/v1/remesh", "<html></html>", "text/html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
  expect_error(json::parse(r->body), "unsupported_media_type", "Content-Type");
  httplib::Headers h = {{"Content-Encoding", "compress"}};
  auto r2 = c.Post("/v1/remesh", h, "x", "application/json");
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->status, 415);
}

TEST_F(ServerTest, BodyTooLargeIs413) {
  std::string big(1536 * 1024, ' ');
  auto c = client();
  auto r = c.Post("/v1/remesh", big, "model/obj");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  expect_error(json::parse(r->body), "too_large", "body");
  // Chunked upload (no Content-Length) is bounded too.
  auto c2 = client();
  size_t sent = 0;
  auto r2 = c2.Post("/v1/remesh", [&](size_t, httplib::DataSink& sink) {
        if (sent >= big.size()) {
          sink.done();
          return true;
        }
        sink.write(big.data() + sent, 64 * 1024);
        sent += 64 * 1024;
        return true;
      }, "model/obj");
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->status, 413);
  // Face limit: max_faces param above the server's cap is capped, so 20 faces with max_faces=10 → 413.
  json j = post_json("/v1/remesh", remesh_body(sphere(8), {{"method", "tpi"}, {"max_faces", 10}}), 413);
  expect_error(j, "too_large", "");
}

TEST_F(ServerTest, NanVertexIs400NamingVertex) {
  auto c = client();
  std::string obj = "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n";
  auto r = c.Post("/v1/remesh?method=tpi", obj, "model/obj");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  expect_error(json::parse(r->body), "invalid_input", "vertices[2]");
  // JSON cannot spell NaN; an overflowing literal is malformed JSON.
  auto r2 = c.Post("/v1/remesh",
                   R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1e999,0],[0,0,1]], "faces": [[0,1,2],[0,1,3],[1,2,3],[0,2,3]]}, "params": {"method": "tpi"}})",
                   "application/json");
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->status, 400) << r2->body;
  expect_error(json::parse(r2->body), "invalid_input", "body");
  // A vertex that is not a number is named.
  auto r3 = c.Post("/v1/remesh",
                   R"({"mesh": {"vertices": [[0,0,0],[1,0,0],[0,null,0],[0,0,1]], "faces": [[0,1,2],[0,1,3],[1,2,3],[0,2,3]]}, "params": {"method": "tpi"}})",
                   "application/json");
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->status, 400) << r3->body;
  expect_error(json::parse(r3->body), "invalid_input", "vertices[2]");
}

TEST_F(ServerTest, UnknownPathAndMethodAreJsonErrors) {
  auto c = client();
  auto r = c.Get("/v2/nothing");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  expect_error(json::parse(r->body), "not_found", "");
  auto r2 = c.Get("/v1/remesh");
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->status, 405);
  expect_error(json::parse(r2->body), "method_not_allowed", "");
}

// -- Hops -------------------------------------------------------------------------------------

json hops_item(const char* type, const json& v) { return {{"type", type}, {"data", v.dump()}}; }

json hops_body(const PolyMesh& m, bool bare_keys, const std::string& pointer) {
  json verts = json::array();
  for (auto& p : m.V) verts.push_back(hops_item("Rhino.Geometry.Point3d", {{"X", p.x()}, {"Y", p.y()}, {"Z", p.z()}}));
  json faces = json::object();
  for (size_t f = 0; f < m.F.size(); ++f) {
    json b = json::array();
    for (int v : m.F[f]) b.push_back(hops_item("System.Int32", v));
    faces[bare_keys ? std::to_string(f) : "{0;" + std::to_string(f) + "}"] = b;
  }
  std::string k0 = bare_keys ? "0" : "{0}";
  return {{"absolutetolerance", 0.01},
          {"angletolerance", 1.0},
          {"modelunits", "Millimeters"},
          {"pointer", pointer},
          {"values", {{{"ParamName", "Vertices"}, {"InnerTree", {{k0, verts}}}},
                      {{"ParamName", "Faces"}, {"InnerTree", faces}},
                      {{"ParamName", "Method"}, {"InnerTree", {{k0, {hops_item("System.String", "tpi")}}}}},
                      {{"ParamName", "Reshape"}, {"InnerTree", {{k0, {hops_item("System.Boolean", true)}}}}},
                      {{"ParamName", "PlanarityTarget"}, {"InnerTree", {{k0, {hops_item("System.Double", 0.5)}}}}}}}};
}

TEST_F(ServerTest, HopsMetadata) {
  auto c = client();
  auto r = c.Get("/remesh");
  ASSERT_TRUE(r && r->status == 200);
  json j = json::parse(r->body);
  ASSERT_TRUE(j["Inputs"].is_array());
  EXPECT_EQ(j["Inputs"][0]["Name"], "Vertices");
  EXPECT_EQ(j["Inputs"][0]["ParamType"], "Point");
  EXPECT_EQ(j["Inputs"][1]["Name"], "Faces");
  EXPECT_EQ(j["Inputs"][1]["ParamType"], "Integer");
  EXPECT_EQ(j["Inputs"][1]["AtLeast"], -1);  // tree access
  std::set<std::string> types;
  for (auto& in : j["Inputs"]) types.insert(in["ParamType"]);
  EXPECT_TRUE(types.count("Number") && types.count("Integer") && types.count("Boolean"));
  std::vector<std::string> outs;
  for (auto& o : j["Outputs"]) outs.push_back(o["Name"]);
  EXPECT_EQ(outs, (std::vector<std::string>{"Vertices", "Faces", "Planarity", "Stats", "StatsJSON"}));
  EXPECT_EQ(j["Outputs"][2]["ParamType"], "Number");
  EXPECT_EQ(j["Outputs"][3]["ParamType"], "Text");
  // Every parameter as the reference Hops server describes one: the item's .NET type, a
  // description and the access (item 1/1, list 1/2^31-1, tree -1/-1; optional inputs 0/1).
  const std::map<std::string, std::string> dotnet = {{"Point", "Rhino.Geometry.Point3d"},
                                                     {"Vector", "Rhino.Geometry.Vector3d"}, {"Integer", "System.Int32"},
                                                     {"Number", "System.Double"}, {"Boolean", "System.Boolean"},
                                                     {"Text", "System.String"}};
  for (const char* side : {"Inputs", "Outputs"})
    for (auto& p : j[side]) {
      EXPECT_EQ(p["ResultType"], dotnet.at(p["ParamType"])) << p.dump();
      EXPECT_TRUE(p["Description"].is_string() && !p["Description"].get<std::string>().empty()) << p.dump();
      ASSERT_TRUE(p["AtLeast"].is_number_integer() && p["AtMost"].is_number_integer()) << p.dump();
    }
  EXPECT_EQ(j["Outputs"][0]["AtMost"], 2147483647);
  EXPECT_EQ(j["Outputs"][1]["AtLeast"], -1);
  EXPECT_EQ(j["Outputs"][3]["AtMost"], 1);
  auto r2 = c.Get("/");
  ASSERT_TRUE(r2 && r2->status == 200);
  json list = json::parse(r2->body);
  ASSERT_TRUE(list.is_array() && !list.empty());
  EXPECT_EQ(list[0]["Uri"], "/remesh");
}

void expect_hops_answer(const json& j, const PolyMesh& m) {
  ASSERT_TRUE(j.contains("values") && j.contains("errors") && j.contains("warnings")) << j.dump().substr(0, 300);
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  ASSERT_EQ(j["values"].size(), 5u);
  std::map<std::string, json> by;
  for (auto& v : j["values"]) by[v["ParamName"]] = v["InnerTree"];
  EXPECT_EQ(by["Vertices"]["{0}"].size(), m.F.size());
  EXPECT_EQ(by["Faces"].size(), m.V.size());  // one branch per output face
  EXPECT_EQ(by["Planarity"]["{0}"].size(), m.V.size());
  // data fields are JSON-encoded strings
  const json& p0 = by["Vertices"]["{0}"][0];
  EXPECT_EQ(p0["type"], "Rhino.Geometry.Point3d");
  json pt = json::parse(p0["data"].get<std::string>());
  EXPECT_TRUE(pt.contains("X") && pt.contains("Y") && pt.contains("Z"));
  json face0 = by["Faces"]["{0}"];
  EXPECT_GE(face0.size(), 3u);
  EXPECT_EQ(face0[0]["type"], "System.Int32");
  // Stats reads as text in a Panel; StatsJSON is the same as JSON.
  const json stats = json::parse(json::parse(by["StatsJSON"]["{0}"][0]["data"].get<std::string>()).get<std::string>());
  ASSERT_TRUE(stats.contains("statistics"));
  const std::string text = json::parse(by["Stats"]["{0}"][0]["data"].get<std::string>()).get<std::string>();
  EXPECT_EQ(text.find('{'), std::string::npos) << text.substr(0, 200);
  EXPECT_NE(text.find("statistics.structure.num_faces: " + stats["statistics"]["structure"]["num_faces"].dump() + "\n"),
            std::string::npos)
      << text.substr(0, 400);
}

TEST_F(ServerTest, HopsSolveWithHopsShapedBody) {
  PolyMesh m = sphere();
  expect_hops_answer(post_json("/solve", hops_body(m, false, "http://127.0.0.1:" + std::to_string(port_) + "/remesh"), 200), m);
  expect_hops_answer(post_json("/solve", hops_body(m, true, "remesh"), 200), m);  // "0" path keys
  expect_hops_answer(post_json("/remesh", hops_body(m, false, ""), 200), m);      // component URI
}

// FeaturePolylines: a point tree, one branch per polyline; a bad point names its branch and index.
TEST_F(ServerTest, HopsFeaturePolylinesAreAPointTree) {
  const PolyMesh m = sphere();
  auto point = [](const Vec3& p) { return hops_item("Rhino.Geometry.Point3d", {{"X", p.x()}, {"Y", p.y()}, {"Z", p.z()}}); };
  const Vec3 a = m.V[m.F[0][0]], b = m.V[m.F[0][1]], c = m.V[m.F[5][2]];
  json body = hops_body(m, false, "remesh");
  body["values"].push_back({{"ParamName", "FeaturePolylines"},
                            {"InnerTree", {{"{0}", {point(a), point(b)}}, {"{1}", {point(b), point(c)}}, {"{2}", json::array()}}}});
  const json j = post_json("/solve", body, 200);
  ASSERT_TRUE(j["errors"].empty()) << j["errors"].dump();
  std::string stats;
  for (auto& v : j["values"])
    if (v["ParamName"] == "StatsJSON") stats = json::parse(v["InnerTree"]["{0}"][0]["data"].get<std::string>()).get<std::string>();
  EXPECT_EQ(json::parse(stats)["statistics"]["features"]["given_polylines"], 2);
  body["values"].back()["InnerTree"]["{1}"][1]["data"] = "{\"X\": 1}";
  const json bad = post_json("/solve", body, 200);
  ASSERT_FALSE(bad["errors"].empty());
  EXPECT_NE(bad["errors"][0].get<std::string>().find("FeaturePolylines{1}[1]"), std::string::npos) << bad.dump();
  json meta = json::parse(client().Get("/remesh")->body);
  bool declared = false;
  for (auto& in : meta["Inputs"])
    declared = declared || (in["Name"] == "FeaturePolylines" && in["ParamType"] == "Point" && in["AtLeast"] == -1);
  EXPECT_TRUE(declared);
}

// Guidance as Hops geometry: GuideCurves and AttractorPoints are point trees (one branch a polyline;
// an attractor branch of one point is a point attractor), Orientation a vector, the attractors'
// radius / factor / falloff lists matched to the branches (the last item repeated).
TEST_F(ServerTest, HopsGuidanceInputsArePointTreesAndAVector) {
  const PolyMesh m = sphere();
  auto point = [](double x, double y, double z) { return hops_item("Rhino.Geometry.Point3d", {{"X", x}, {"Y", y}, {"Z", z}}); };
  auto tree = [](const char* name, const json& inner) { return json{{"ParamName", name}, {"InnerTree", inner}}; };
  json body = hops_body(m, false, "remesh");
  body["values"][2]["InnerTree"]["{0}"][0] = hops_item("System.String", "dupin");
  for (const json& v :
       {tree("GuideCurves", {{"{0}", {point(-1, 0, 0), point(0, 0, 1), point(1, 0, 0)}}, {"{1}", json::array()}}),
        tree("Orientation", {{"{0}", {hops_item("Rhino.Geometry.Vector3d", {{"X", 1}, {"Y", 0}, {"Z", 0}})}}}),
        tree("AttractorPoints", {{"{0}", {point(0, 0, 1)}}, {"{1}", {point(0, 0, -1), point(1, 0, 0)}}}),
        tree("AttractorRadius", {{"{0}", {hops_item("System.Double", 0.8)}}}),
        tree("AttractorFactor", {{"{0}", {hops_item("System.Double", 0.5), hops_item("System.Double", 0.7)}}}),
        tree("AttractorFalloff", {{"{0}", {hops_item("System.String", "smooth")}}}),
        tree("GuideWeight", {{"{0}", {hops_item("System.Double", 20)}}}),
        tree("MaxPanelDiameter", {{"{0}", {hops_item("System.Double", 0.5)}}})})
    body["values"].push_back(v);
  const api::RemeshRequest r = api::hops::parse_solve(body);
  ASSERT_EQ(r.options.field.guide_curves.size(), 1u);
  EXPECT_EQ(r.options.field.guide_curves[0], (std::vector<Vec3>{{-1, 0, 0}, {0, 0, 1}, {1, 0, 0}}));
  EXPECT_EQ(r.options.field.orientation, Vec3(1, 0, 0));
  EXPECT_EQ(r.options.field.guide_weight, 20);
  EXPECT_EQ(r.options.guidance.max_panel_diameter, 0.5);
  const auto& a = r.options.guidance.attractors;
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].points, (std::vector<Vec3>{{0, 0, 1}}));
  EXPECT_EQ(a[1].points, (std::vector<Vec3>{{0, 0, -1}, {1, 0, 0}}));
  EXPECT_EQ(a[0].radius, 0.8);
  EXPECT_EQ(a[1].radius, 0.8);  // the last radius repeated
  EXPECT_EQ(a[0].factor, 0.5);
  EXPECT_EQ(a[1].factor, 0.7);
  EXPECT_EQ(a[1].falloff, Falloff::Smooth);

  // The solve runs with them: the attractors shrink the cells, the size limit is reported.
  const json j = post_json("/solve", body, 200);
  ASSERT_TRUE(j["errors"].empty()) << j["errors"].dump();
  std::string stats;
  for (auto& v : j["values"])
    if (v["ParamName"] == "StatsJSON") stats = json::parse(v["InnerTree"]["{0}"][0]["data"].get<std::string>()).get<std::string>();
  const json ps = json::parse(stats)["statistics"]["panel_size"];
  EXPECT_LE(ps["size_multiplier"]["min"].get<double>(), 0.7) << ps.dump();
  EXPECT_TRUE(ps.contains("faces_above_max")) << ps.dump();

  // Errors name the Hops input.
  auto error_of = [&](const std::function<void(json&)>& edit) {
    json b = body;
    edit(b);
    try {
      api::hops::parse_solve(b);
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  auto find = [](json& b, const char* name) -> json& {
    for (auto& v : b["values"])
      if (v["ParamName"] == name) return v["InnerTree"];
    throw std::logic_error(name);
  };
  EXPECT_EQ(error_of([&](json& b) { find(b, "GuideCurves")["{0}"][1]["data"] = "{\"X\": 1}"; }), "GuideCurves{0}[1]");
  EXPECT_EQ(error_of([&](json& b) { find(b, "GuideCurves")["{0}"].erase(1); find(b, "GuideCurves")["{0}"].erase(1); }),
            "GuideCurves{0}");  // one point is no polyline
  EXPECT_EQ(error_of([&](json& b) { find(b, "Orientation")["{0}"][0]["data"] = "[1, 0, 0]"; }), "Orientation");
  EXPECT_EQ(error_of([&](json& b) { find(b, "AttractorPoints")["{1}"][0]["data"] = "{\"Y\": 1}"; }), "AttractorPoints{1}[0]");
  EXPECT_EQ(error_of([&](json& b) { find(b, "AttractorRadius")["{0}"] = json::array(); }), "AttractorRadius");
  EXPECT_EQ(error_of([&](json& b) { find(b, "AttractorRadius")["{0}"][0] = hops_item("System.Double", -1); }), "AttractorRadius");
  EXPECT_EQ(error_of([&](json& b) { find(b, "AttractorFactor")["{0}"][1] = hops_item("System.Double", 0); }), "AttractorFactor");
  EXPECT_EQ(error_of([&](json& b) { find(b, "AttractorFalloff")["{0}"][0] = hops_item("System.String", "cubic"); }), "AttractorFalloff");
  EXPECT_EQ(error_of([&](json& b) { find(b, "MaxPanelDiameter")["{0}"][0] = hops_item("System.Double", -1); }), "MaxPanelDiameter");
  // OrientationAngle: the rows' angle in plan instead of the vector, never both.
  json by_angle = body;
  for (auto& v : by_angle["values"])
    if (v["ParamName"] == "Orientation") v = tree("OrientationAngle", {{"{0}", {hops_item("System.Double", 90)}}});
  EXPECT_EQ(api::hops::parse_solve(by_angle).options.field.orientation, Vec3(0, 1, 0));
  EXPECT_EQ(error_of([&](json& b) { b["values"].push_back(tree("OrientationAngle", {{"{0}", {hops_item("System.Double", 30)}}})); }),
            "OrientationAngle");
  EXPECT_EQ(error_of([&](json& b) {
              for (auto& v : b["values"])
                if (v["ParamName"] == "Orientation") v = tree("OrientationAngle", {{"{0}", {hops_item("System.String", "east")}}});
            }),
            "OrientationAngle");

  const json meta = json::parse(client().Get("/remesh")->body);
  std::map<std::string, json> in;
  for (auto& p : meta["Inputs"]) in[p["Name"]] = p;
  for (const char* name : {"GuideCurves", "AttractorPoints"}) {
    EXPECT_EQ(in[name]["ParamType"], "Point") << name;
    EXPECT_EQ(in[name]["AtLeast"], -1) << name;  // a tree
  }
  EXPECT_EQ(in["Orientation"]["ParamType"], "Vector");
  EXPECT_EQ(in["Orientation"]["ResultType"], "Rhino.Geometry.Vector3d");
  for (const char* name : {"OrientationAngle", "AttractorRadius", "AttractorFactor", "GuideRadius", "GuideWeight", "MaxPanelDiameter", "MinPanelDiameter"})
    EXPECT_EQ(in[name]["ParamType"], "Number") << name;
  EXPECT_EQ(in["GuideHard"]["ParamType"], "Boolean");
  EXPECT_EQ(in["AttractorFalloff"]["ParamType"], "Text");
  EXPECT_EQ(in["AttractorCombine"]["ParamType"], "Text");
}

TEST_F(ServerTest, HopsFailureStillAnswersValuesErrorsWarnings) {
  auto check = [](const json& j, const std::string& needle) {
    ASSERT_TRUE(j.contains("values") && j.contains("errors") && j.contains("warnings")) << j.dump();
    EXPECT_TRUE(j["values"].empty());
    ASSERT_FALSE(j["errors"].empty());
    EXPECT_NE(j["errors"][0].get<std::string>().find(needle), std::string::npos) << j.dump();
  };
  PolyMesh m = sphere(8);
  json b = hops_body(m, false, "remesh");
  b["values"].erase(1);  // no Faces
  check(post_json("/solve", b, 200), "Faces");
  check(post_json("/solve", hops_body(m, false, "http://h/other"), 200), "unknown component");
  json bad = hops_body(m, false, "remesh");
  bad["values"][0]["InnerTree"]["{0}"][3]["data"] = "{\"X\": 1}";
  check(post_json("/solve", bad, 200), "Vertices[3]");
  // Faces wired without grafting: every index in one branch. The error says what to do.
  json flat = hops_body(m, false, "remesh");
  json all = json::array();
  for (auto& br : flat["values"][1]["InnerTree"].items())
    for (auto& it : br.value()) all.push_back(it);
  flat["values"][1]["InnerTree"] = {{"{0}", all}};
  check(post_json("/solve", flat, 200), "graft");
  auto c = client();
  auto r = c.Post("/solve", "{not json", "application/json");
  ASSERT_TRUE(r && r->status == 200);
  check(json::parse(r->body), "malformed");
}

// -- pool, deadlines, disconnects, metrics ------------------------------------------------------

TEST_F(ServerTest, FullQueueIs503WithRetryAfter) {
  std::atomic<bool> open{false};
  srv_->set_test_hook([&](const CancelToken& t) {
    while (!open && !t.is_cancelled()) std::this_thread::sleep_for(2ms);
  });
  const std::string body = remesh_body(sphere(8), {{"method", "tpi"}}).dump();
  std::vector<std::future<int>> accepted;
  for (int k = 0; k < 4; ++k) {  // 2 workers + 2 queued
    accepted.push_back(std::async(std::launch::async, [&] {
      auto c = client();
      auto r = c.Post("/v1/remesh", body, "application/json");
      return r ? r->status : -1;
    }));
    // Wait until this one is running or queued, so the order is deterministic.
    for (int w = 0; w < 500; ++w) {
      std::string mt = metrics_text();
      if (test::prom_value(mt, "dupin_workers_busy") + test::prom_value(mt, "dupin_queue_depth") >= k + 1) break;
      std::this_thread::sleep_for(5ms);
    }
  }
  std::string mt = metrics_text();
  EXPECT_EQ(test::prom_value(mt, "dupin_workers_busy"), 2);
  EXPECT_EQ(test::prom_value(mt, "dupin_queue_depth"), 2);
  const double rejected_before = test::prom_value(mt, "dupin_rejected_requests_total{reason=\"queue_full\"}");

  auto c = client();
  auto r = c.Post("/v1/remesh", body, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_FALSE(r->get_header_value("Retry-After").empty());
  expect_error(json::parse(r->body), "busy", "");
  auto ready = c.Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 503);
  EXPECT_EQ(json::parse(ready->body)["status"], "saturated");
  EXPECT_EQ(test::prom_value(metrics_text(), "dupin_rejected_requests_total{reason=\"queue_full\"}"), rejected_before + 1);

  open = true;
  for (auto& f : accepted) EXPECT_EQ(f.get(), 200);  // none lost
  auto ready2 = c.Get("/readyz");
  ASSERT_TRUE(ready2);
  EXPECT_EQ(ready2->status, 200);
}

TEST_F(ServerTest, DeadlineIs504AndFreesTheWorker) {
  auto t0 = std::chrono::steady_clock::now();
  json j = post_json("/v1/remesh", remesh_body(sphere(8), {{"method", "tpi"}, {"timeout_s", 0.3}, {"_test_sleep_ms", 20000}}), 504);
  expect_error(j, "timeout", "");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  bool freed = false;
  for (int w = 0; w < 200 && !freed; ++w) {
    freed = test::prom_value(metrics_text(), "dupin_workers_busy") == 0;
    if (!freed) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(freed);
}

TEST_F(ServerTest, ClientDisconnectCancelsTheJob) {
  const double before = std::max(0.0, test::prom_value(metrics_text(), "dupin_cancelled_jobs_total{reason=\"disconnect\"}"));
  std::string body = remesh_body(sphere(8), {{"method", "tpi"}, {"_test_sleep_ms", 30000}}).dump();
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port_));
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  std::string req = "POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\n\r\n" + body;
  ASSERT_EQ(send(fd, req.data(), req.size(), 0), static_cast<ssize_t>(req.size()));
  for (int w = 0; w < 400 && test::prom_value(metrics_text(), "dupin_workers_busy") < 1; ++w) std::this_thread::sleep_for(5ms);
  close(fd);
  bool cancelled = false;
  for (int w = 0; w < 400 && !cancelled; ++w) {
    std::string mt = metrics_text();
    cancelled = test::prom_value(mt, "dupin_cancelled_jobs_total{reason=\"disconnect\"}") >= before + 1 &&
                test::prom_value(mt, "dupin_workers_busy") == 0;
    if (!cancelled) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(cancelled);
}

TEST_F(ServerTest, MetricsCountRequestsAndStages) {
  const std::string series = "dupin_http_requests_total{route=\"/livez\",method=\"GET\",status=\"200\"}";
  auto c = client();
  c.Get("/livez");
  // Counted by the access logger after the response is written: the client can ask /metrics
  // (on another connection) before that, so poll for the first count too.
  double before = test::prom_value(metrics_text(), series);
  for (int w = 0; w < 200 && before < 1; ++w) {
    std::this_thread::sleep_for(5ms);
    before = test::prom_value(metrics_text(), series);
  }
  ASSERT_GE(before, 1);
  for (int k = 0; k < 3; ++k) c.Get("/livez");
  // Counted by the access logger, after the response is written: the last /livez may still be
  // uncounted when /metrics answers on another connection (seen under ASan): poll briefly.
  double after = test::prom_value(metrics_text(), series);
  for (int w = 0; w < 200 && after < before + 3; ++w) {
    std::this_thread::sleep_for(5ms);
    after = test::prom_value(metrics_text(), series);
  }
  EXPECT_EQ(after, before + 3);
  post_json("/v1/remesh", remesh_body(sphere(8), {{"method", "tpi"}}), 200);
  // The request counter is updated after the response is written: poll briefly.
  const std::string remesh_series = "dupin_http_requests_total{route=\"/v1/remesh\",method=\"POST\",status=\"200\"}";
  std::string mt = metrics_text();
  for (int w = 0; w < 200 && test::prom_value(mt, remesh_series) < 1; ++w) {
    std::this_thread::sleep_for(5ms);
    mt = metrics_text();
  }
  EXPECT_GE(test::prom_value(mt, "dupin_stage_duration_seconds_count{stage=\"tpi\"}"), 1);
  EXPECT_GE(test::prom_value(mt, "dupin_http_requests_total{route=\"/v1/remesh\",method=\"POST\",status=\"200\"}"), 1);
  EXPECT_GE(test::prom_value(mt, "dupin_http_request_duration_seconds_count{route=\"/v1/remesh\"}"), 1);
  EXPECT_EQ(test::prom_value(mt, "dupin_workers"), 2);
  EXPECT_EQ(test::prom_value(mt, "dupin_queue_capacity"), 2);
}

TEST_F(ServerTest, HealthEndpoints) {
  auto c = client();
  auto l = c.Get("/livez");
  ASSERT_TRUE(l);
  EXPECT_EQ(json::parse(l->body)["status"], "ok");
  auto r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(json::parse(r->body)["status"], "ready");
}

// -- the server against api/openapi.yaml ------------------------------------------------------

// Follows "$ref": "#/components/schemas/X".
const json& resolve(const json& spec, const json& node) {
  if (!node.is_object() || !node.contains("$ref")) return node;
  std::string ref = node["$ref"];
  const json* cur = &spec;
  std::stringstream ss(ref.substr(2));
  std::string part;
  while (std::getline(ss, part, '/')) cur = &(*cur)[part];
  return resolve(spec, *cur);
}

// Every `required` key present, recursively through properties and array items.
void check_schema(const json& spec, const json& schema_node, const json& value, const std::string& where) {
  const json& s = resolve(spec, schema_node);
  if (!s.is_object()) return;
  if (s.contains("required")) {
    for (auto& k : s["required"]) {
      EXPECT_TRUE(value.is_object() && value.contains(k.get<std::string>())) << where << ": missing " << k;
    }
  }
  if (s.contains("properties") && value.is_object())
    for (auto it = s["properties"].begin(); it != s["properties"].end(); ++it)
      if (value.contains(it.key()) && !value[it.key()].is_null())
        check_schema(spec, it.value(), value[it.key()], where + "." + it.key());
  if (s.contains("items") && value.is_array())
    for (size_t i = 0; i < std::min<size_t>(value.size(), 3); ++i) check_schema(spec, s["items"], value[i], where + "[" + std::to_string(i) + "]");
}

TEST_F(ServerTest, ServerMatchesOpenApi) {
  json spec = test::MiniYaml::parse(test::read_text(std::string(DUPIN_SOURCE_DIR) + "/api/openapi.yaml"));
  ASSERT_EQ(spec["openapi"], "3.0.3");
  ASSERT_TRUE(spec["paths"].is_object());
  const std::set<std::string> expected = {"/v1/remesh", "/v1/info", "/livez", "/readyz", "/metrics", "/", "/remesh", "/solve"};
  std::set<std::string> paths;
  for (auto it = spec["paths"].begin(); it != spec["paths"].end(); ++it) paths.insert(it.key());
  EXPECT_EQ(paths, expected);

  PolyMesh m = sphere(8);
  auto c = client();
  int checked = 0;
  for (auto p = spec["paths"].begin(); p != spec["paths"].end(); ++p) {
    for (auto op = p.value().begin(); op != p.value().end(); ++op) {
      const std::string path = p.key(), method = op.key();
      httplib::Result r = method == "get" ? c.Get(path.c_str())
                          : path == "/v1/remesh"
                              ? c.Post(path.c_str(), remesh_body(m, {{"method", "tpi"}}).dump(), "application/json")
                              : c.Post(path.c_str(), hops_body(m, false, "remesh").dump(), "application/json");
      ASSERT_TRUE(r) << method << " " << path;
      const json& responses = op.value()["responses"];
      const std::string status = std::to_string(r->status);
      ASSERT_TRUE(responses.contains(status)) << method << " " << path << " answered undeclared " << status;
      const json& resp = resolve(spec, responses[status]);
      if (resp.contains("content") && resp["content"].contains("application/json")) {
        EXPECT_NE(r->get_header_value("Content-Type").find("application/json"), std::string::npos) << path;
        check_schema(spec, resp["content"]["application/json"]["schema"], json::parse(r->body), method + " " + path);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
  // The error schema against a real error.
  auto e = c.Post("/v1/remesh", "{", "application/json");
  ASSERT_TRUE(e);
  check_schema(spec, spec["components"]["schemas"]["Error"], json::parse(e->body), "error");
}

// -- graceful drain (own server: it ends) -------------------------------------------------------

// A server of its own on a free port with one worker.
server::ServerConfig one_worker(int queue) {
  server::ServerConfig cfg;
  cfg.host = "127.0.0.1";
  cfg.port = 0;
  cfg.workers = 1;
  cfg.queue = queue;
  cfg.log_format = "none";
  return cfg;
}

TEST(ServerDrain, DrainFinishesInFlightAndRefusesNewWork) {
  server::Server srv(one_worker(1));
  const int port = srv.start();
  std::atomic<bool> open{false};
  srv.set_test_hook([&](const CancelToken& t) {
    while (!open && !t.is_cancelled()) std::this_thread::sleep_for(2ms);
  });
  const std::string body = remesh_body(sphere(8), {{"method", "tpi"}}).dump();
  auto inflight = std::async(std::launch::async, [&] {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(30, 0);
    auto r = c.Post("/v1/remesh", body, "application/json");
    return r ? r->status : -1;
  });
  httplib::Client c("127.0.0.1", port);
  for (int w = 0; w < 400; ++w) {
    auto m = c.Get("/metrics");
    if (m && test::prom_value(m->body, "dupin_workers_busy") == 1) break;
    std::this_thread::sleep_for(5ms);
  }
  // _test_* params are unknown without --test-hooks.
  auto hooked = c.Post("/v1/remesh", remesh_body(sphere(8), {{"_test_sleep_ms", 1}}).dump(), "application/json");
  ASSERT_TRUE(hooked);
  EXPECT_EQ(hooked->status, 400);

  auto drained = std::async(std::launch::async, [&] { srv.drain_and_stop(); });
  for (int w = 0; w < 400 && !srv.draining(); ++w) std::this_thread::sleep_for(1ms);
  auto ready = c.Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 503);
  EXPECT_EQ(json::parse(ready->body)["status"], "draining");
  auto refused = c.Post("/v1/remesh", body, "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_FALSE(refused->get_header_value("Retry-After").empty());
  open = true;
  EXPECT_EQ(inflight.get(), 200);  // the in-flight request is answered
  EXPECT_EQ(drained.wait_for(10s), std::future_status::ready);
}

TEST(ServerConfig, FlagsWinOverEnvironment) {
  setenv("DUPIN_PORT", "9999", 1);
  setenv("DUPIN_WORKERS", "3", 1);
  setenv("DUPIN_LOG_FORMAT", "text", 1);
  const char* argv[] = {"dupin-server", "--port", "1234", "--queue=5", "--max-faces", "77"};
  auto cfg = server::parse_config(6, argv);
  EXPECT_EQ(cfg.port, 1234);
  EXPECT_EQ(cfg.workers, 3);
  EXPECT_EQ(cfg.queue, 5);
  EXPECT_EQ(cfg.max_faces, 77);
  EXPECT_EQ(cfg.log_format, "text");
  const char* bad[] = {"dupin-server", "--port", "http"};
  EXPECT_THROW(server::parse_config(3, bad), std::invalid_argument);
  const char* unknown[] = {"dupin-server", "--prot", "1"};
  EXPECT_THROW(server::parse_config(3, unknown), std::invalid_argument);
  unsetenv("DUPIN_PORT");
  unsetenv("DUPIN_WORKERS");
  unsetenv("DUPIN_LOG_FORMAT");
}

TEST(ServerHops, PathKeys) {
  EXPECT_EQ(api::hops::parse_path("{0;12}", "f"), (std::vector<int>{0, 12}));
  EXPECT_EQ(api::hops::parse_path("3", "f"), (std::vector<int>{3}));
  EXPECT_THROW(api::hops::parse_path("{a}", "f"), InvalidInput);
  EXPECT_TRUE(api::hops::pointer_is_remesh("http://localhost:8080/remesh"));
  EXPECT_TRUE(api::hops::pointer_is_remesh("/remesh/"));
  EXPECT_FALSE(api::hops::pointer_is_remesh("http://localhost:8080/other"));
}

}  // namespace

// A stage that ignores its cancel (one long sparse factorisation cannot be interrupted): after
// the 504 the worker is given up within a second, so the next request runs at once instead of
// waiting for the stuck one or getting a 503.
TEST(ServerCancel, AStageThatIgnoresItsCancelFreesTheWorkerWithinASecond) {
  std::atomic<bool> first{true}, stuck_done{false};  // before the server: its hook reads them
  server::Server srv(one_worker(0));
  const int port = srv.start();
  srv.set_test_hook([&](const CancelToken&) {
    if (!first.exchange(false)) return;
    std::this_thread::sleep_for(4s);  // deaf to the token
    stuck_done = true;
  });
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(30, 0);
  const auto t0 = std::chrono::steady_clock::now();
  auto slow = c.Post("/v1/remesh", remesh_body(sphere(8), {{"method", "tpi"}, {"timeout_s", 0.3}}).dump(), "application/json");
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->status, 504);
  const auto t504 = std::chrono::steady_clock::now();
  EXPECT_LT(t504 - t0, 2s);
  int status = 0;
  // Without the hand-over this is 503 (the only worker busy, no queue) until the stuck job ends.
  while (std::chrono::steady_clock::now() - t504 < 3s) {
    auto next = c.Post("/v1/remesh", remesh_body(sphere(8), {{"method", "tpi"}}).dump(), "application/json");
    ASSERT_TRUE(next);
    status = next->status;
    if (status != 503) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(status, 200);
  EXPECT_LT(std::chrono::steady_clock::now() - t504, 1s) << "the worker was not freed within a second";
  EXPECT_FALSE(stuck_done) << "the next request waited for the stuck one";
  for (int w = 0; w < 500 && !stuck_done; ++w) std::this_thread::sleep_for(10ms);
  srv.stop();
}
