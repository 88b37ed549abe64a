// The server's root: Hops clients get the component list (JSON), a browser the viewer or, when
// the viewer is off, an index page naming the endpoints.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "local_server.h"

using namespace dupin;

namespace {

TEST(ServerRoot, HopsGetsTheComponentListAndABrowserTheViewer) {
  server::ServerConfig cfg;
  cfg.viewer_dir = DUPIN_SOURCE_DIR "/clients";  // any folder: the viewer is "on"
  test::LocalServer s(cfg);
  auto c = s.client();
  auto hops = c.Get("/");
  ASSERT_TRUE(hops);
  EXPECT_EQ(hops->status, 200);
  EXPECT_EQ(nlohmann::json::parse(hops->body)[0]["Uri"], "/remesh");
  auto browser = c.Get("/", {{"Accept", "text/html,application/xhtml+xml,*/*;q=0.8"}});
  ASSERT_TRUE(browser);
  EXPECT_EQ(browser->status, 303);
  EXPECT_EQ(browser->get_header_value("Location"), "/viewer/");
}

TEST(ServerRoot, WithoutTheViewerABrowserGetsAnIndexPage) {
  server::ServerConfig cfg;
  cfg.viewer_dir = "";
  test::LocalServer s(cfg);
  auto c = s.client();
  auto r = c.Get("/", {{"Accept", "text/html"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(r->body.find("/v1/remesh"), std::string::npos);
  EXPECT_NE(r->body.find("DUPIN_VIEWER_DIR"), std::string::npos);
}

}  // namespace
