// CORS: the allow-list parser, and a server with and without one answering preflights and
// cross-origin calls the way browsers expect (in process, on a loopback port).
#include <gtest/gtest.h>

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "config.h"
#include "cors.h"
#include "local_server.h"

using namespace dupin;
using nlohmann::json;

namespace {

TEST(CorsPolicy, ParsesAListOfOriginsAndMatchesThemExactly) {
  const auto p = server::parse_cors_origins(" http://localhost:5173, HTTPS://Example.org/ ");
  ASSERT_EQ(p.origins.size(), 2u);
  EXPECT_TRUE(p.allows("http://localhost:5173"));
  EXPECT_TRUE(p.allows("https://example.org"));
  EXPECT_FALSE(p.allows("http://localhost:5174"));
  EXPECT_FALSE(p.allows("https://example.org.evil.com"));
  EXPECT_FALSE(p.allows(""));
  EXPECT_FALSE(server::parse_cors_origins("").enabled());
  EXPECT_TRUE(server::parse_cors_origins("*").allows("http://anything:1"));
}

TEST(CorsPolicy, RejectsEntriesThatAreNotOrigins) {
  for (const char* bad : {"localhost:5173", "http://x/app", "ftp://x", "http://", "http://a b"}) {
    try {
      server::parse_cors_origins(std::string("http://ok, ") + bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(CorsConfig, ABadOriginStopsTheServerFromStartingWithTheVariableNamed) {
  const char* argv[] = {"dupin-server", "--cors-origins", "example.org"};
  try {
    server::parse_config(3, argv);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--cors-origins"), std::string::npos) << e.what();
  }
}

// A server whose allow-list is `origins`.
test::LocalServer cors_server(const std::string& origins) {
  server::ServerConfig cfg;
  cfg.cors_origins = origins;
  return test::LocalServer(cfg);
}

httplib::Headers preflight(const std::string& origin) {
  return {{"Origin", origin},
          {"Access-Control-Request-Method", "POST"},
          {"Access-Control-Request-Headers", "content-type, content-encoding"}};
}

const std::string kPage = "http://127.0.0.1:5173";

// A TPI remesh of a 4×4-vertex height field (four interior vertices): small and fast.
std::string tiny_body() {
  json v = json::array(), f = json::array();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) v.push_back({i, j, 0.1 * (i - 1.5) * (j - 1.5)});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int a = 4 * i + j;
      f.push_back({a, a + 4, a + 5});
      f.push_back({a, a + 5, a + 1});
    }
  return json{{"mesh", {{"vertices", v}, {"faces", f}}}, {"params", {{"method", "tpi"}}}}.dump();
}

TEST(CorsServerTest, PreflightFromAnAllowedOriginListsTheMethodsAndHeaders) {
  auto s = cors_server(kPage + ", https://studio.example");
  auto c = s.client();
  auto r = c.Options("/v1/remesh", preflight(kPage));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), kPage);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Methods"), "POST, OPTIONS");
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Headers"), "content-type, content-encoding");
  EXPECT_NE(r->get_header_value("Vary").find("Origin"), std::string::npos);
  EXPECT_FALSE(r->get_header_value("Access-Control-Max-Age").empty());
}

TEST(CorsServerTest, ACallFromAnAllowedOriginCarriesTheHeadersOnSuccessAndOnError) {
  auto s = cors_server(kPage);
  auto c = s.client();
  auto ok = c.Post("/v1/remesh", {{"Origin", kPage}}, tiny_body(), "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body.substr(0, 300);
  EXPECT_EQ(ok->get_header_value("Access-Control-Allow-Origin"), kPage);
  EXPECT_NE(ok->get_header_value("Access-Control-Expose-Headers").find("Retry-After"), std::string::npos);
  auto bad = c.Post("/v1/remesh", {{"Origin", kPage}}, "{", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_EQ(bad->get_header_value("Access-Control-Allow-Origin"), kPage);
  auto info = c.Get("/v1/info", {{"Origin", kPage}});
  ASSERT_TRUE(info);
  EXPECT_EQ(info->get_header_value("Access-Control-Allow-Origin"), kPage);
}

TEST(CorsServerTest, AnotherOriginGetsNoCorsHeadersAndItsPreflightA403ThatSaysWhy) {
  auto s = cors_server(kPage);
  auto c = s.client();
  auto r = c.Options("/v1/remesh", preflight("http://elsewhere.example"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
  const json j = json::parse(r->body);
  EXPECT_EQ(j["error"]["code"], "cors_origin_not_allowed");
  EXPECT_NE(j["error"]["message"].get<std::string>().find("DUPIN_CORS_ORIGINS"), std::string::npos);
  auto post = c.Post("/v1/remesh", {{"Origin", "http://elsewhere.example"}}, tiny_body(), "application/json");
  ASSERT_TRUE(post);
  EXPECT_FALSE(post->has_header("Access-Control-Allow-Origin"));
}

TEST(CorsServerTest, WithoutAnAllowListNoOriginIsAllowedAndPlainOptionsListsTheMethods) {
  auto s = cors_server("");
  auto c = s.client();
  auto r = c.Options("/v1/remesh", preflight(kPage));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(json::parse(r->body)["error"]["message"].get<std::string>().find("not set"), std::string::npos);
  auto plain = c.Options("/v1/info");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->status, 204);
  EXPECT_EQ(plain->get_header_value("Allow"), "GET, OPTIONS");
  auto unknown = c.Options("/v2/nothing", preflight(kPage));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

TEST(CorsServerTest, AnyOriginWithAStar) {
  auto s = cors_server("*");
  auto c = s.client();
  auto r = c.Options("/v1/remesh", preflight("http://any.example:8000"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 204);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "http://any.example:8000");
}

}  // namespace
