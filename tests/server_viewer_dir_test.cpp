// Where the server finds the web viewer: DUPIN_VIEWER_DIR / --viewer-dir win, else the folder
// next to the executable (installed and container layout), else the source tree; the startup
// line says which, or why /viewer/ is off.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "config.h"
#include "viewer_dir.h"

using namespace dupin::server;
namespace fs = std::filesystem;

namespace {

// A scratch prefix laid out like an install: <root>/bin/dupin-server, <root>/src/clients/viewer/dist.
class ViewerDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("dupin-viewer-dir-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "bin");
    std::ofstream(root_ / "bin" / "dupin-server") << "";
    unsetenv("DUPIN_VIEWER_DIR");
  }
  void TearDown() override {
    unsetenv("DUPIN_VIEWER_DIR");
    fs::remove_all(root_);
  }
  std::string exe() const { return (root_ / "bin" / "dupin-server").string(); }
  std::string installed() const { return (root_ / "share" / "dupin" / "viewer").string(); }
  std::string source() const { return (root_ / "src" / "clients" / "viewer" / "dist").string(); }

  fs::path root_;
};

TEST_F(ViewerDirTest, LooksNextToTheExecutableFirstThenInTheSourceTree) {
  const auto c = viewer_dir_candidates(exe(), source());
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].path, installed());
  EXPECT_EQ(c[0].where, "next to the executable");
  EXPECT_EQ(c[1].path, source());
  EXPECT_EQ(c[1].where, "in the source tree");
  // An unreadable /proc/self/exe leaves only the source tree.
  ASSERT_EQ(viewer_dir_candidates("", source()).size(), 1u);
}

TEST_F(ViewerDirTest, PicksTheFirstCandidateThatIsAFolder) {
  const auto c = viewer_dir_candidates(exe(), source());
  EXPECT_EQ(first_viewer_dir(c), "") << "nothing built: off";
  fs::create_directories(source());
  EXPECT_EQ(first_viewer_dir(c), source());
  fs::create_directories(installed());
  EXPECT_EQ(first_viewer_dir(c), installed()) << "an installed viewer wins over the source tree's";
  fs::remove_all(installed());
  std::ofstream(installed()) << "not a folder";
  EXPECT_EQ(first_viewer_dir(c), source());
}

TEST_F(ViewerDirTest, TheDefaultIsRelativeToThisProcessAndThisSourceTree) {
  const auto c = default_viewer_dir_candidates();
  ASSERT_EQ(c.size(), 2u);
  // This test runs as <build>/tests/server_viewer_dir_test.
  EXPECT_EQ(c[0].path, (fs::canonical(DUPIN_BINARY_DIR) / "share" / "dupin" / "viewer").string());
  EXPECT_EQ(c[1].path, (fs::path(DUPIN_SOURCE_DIR) / "clients" / "viewer" / "dist").lexically_normal().string());
}

TEST_F(ViewerDirTest, TheVariableAndTheFlagOverrideTheDefault) {
  fs::create_directories(source());
  const char* none[] = {"dupin-server"};
  ServerConfig c = parse_config(1, none);
  EXPECT_EQ(c.viewer_dir, default_viewer_dir());
  EXPECT_EQ(c.viewer_dir_set_by, "");

  setenv("DUPIN_VIEWER_DIR", source().c_str(), 1);
  c = parse_config(1, none);
  EXPECT_EQ(c.viewer_dir, source());
  EXPECT_EQ(c.viewer_dir_set_by, "DUPIN_VIEWER_DIR");

  const std::string flag = "--viewer-dir=" + installed();
  const char* with_flag[] = {"dupin-server", flag.c_str()};
  c = parse_config(2, with_flag);
  EXPECT_EQ(c.viewer_dir, installed()) << "flags win over the environment";
  EXPECT_EQ(c.viewer_dir_set_by, "--viewer-dir");
}

TEST_F(ViewerDirTest, AnEmptyVariableTurnsTheViewerOff) {
  setenv("DUPIN_VIEWER_DIR", "", 1);
  const char* none[] = {"dupin-server"};
  const ServerConfig c = parse_config(1, none);
  EXPECT_EQ(c.viewer_dir, "");
  EXPECT_EQ(c.viewer_dir_set_by, "DUPIN_VIEWER_DIR");
}

TEST_F(ViewerDirTest, TheStartupLineSaysWhereOrWhyNot) {
  const auto c = viewer_dir_candidates(exe(), source());
  fs::create_directories(installed());
  EXPECT_EQ(describe_viewer_dir(installed(), "", c),
            "viewer: /viewer/ served from " + installed() + " (next to the executable)");
  EXPECT_EQ(describe_viewer_dir(installed(), "DUPIN_VIEWER_DIR", c),
            "viewer: /viewer/ served from " + installed() + " (DUPIN_VIEWER_DIR)");
  EXPECT_EQ(describe_viewer_dir("", "--viewer-dir", c), "viewer: off (--viewer-dir is empty)");

  const std::string missing = describe_viewer_dir(source(), "DUPIN_VIEWER_DIR", c);
  EXPECT_EQ(missing, "viewer: off (" + source() + ", DUPIN_VIEWER_DIR, is not a folder)");

  const std::string none = describe_viewer_dir("", "", c);
  EXPECT_EQ(none.rfind("viewer: off (no built viewer at " + installed() + " or " + source() + ";", 0), 0u) << none;
  EXPECT_NE(none.find("npm run build"), std::string::npos) << none;
  EXPECT_NE(none.find("DUPIN_VIEWER_DIR"), std::string::npos) << none;
}

}  // namespace
