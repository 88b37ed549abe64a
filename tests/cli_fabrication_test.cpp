// `dupin remesh --panels panels.json --cut-sheets sheets.svg|.dxf`: the fabrication stage's
// schedule and sheets as files, one panel per output face; a sheet file of another kind is a
// usage error before any work.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "generate/generators.h"
#include "io/mesh_io.h"

namespace dupin {
namespace {

namespace fs = std::filesystem;

class CliFabrication : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("dupin_cli_fabrication_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    write_mesh((*dir_ / "in.obj").string(), to_poly_mesh(generate_shape("sphere", {.resolution = 8})));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static int remesh(const std::string& flags) {
    const std::string cmd = std::string(DUPIN_BINARY_DIR) + "/cli/dupin remesh " + (*dir_ / "in.obj").string() + " -o " +
                            (*dir_ / "out.obj").string() + " --quiet --method tpi " + flags + " > " +
                            (*dir_ / "stdout.log").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(CliFabrication, WritesPanelsAndSheets) {
  const fs::path panels = *dir_ / "panels.json", svg = *dir_ / "sheets.svg", dxf = *dir_ / "sheets.dxf";
  ASSERT_EQ(remesh("--panels " + panels.string() + " --cut-sheets " + svg.string() + " --joint-width 0.001"), 0)
      << read(*dir_ / "stdout.log");
  const int faces = read_mesh((*dir_ / "out.obj").string()).num_faces();
  const nlohmann::json j = nlohmann::json::parse(read(panels));
  EXPECT_EQ(int(j["panels"].size()), faces);
  EXPECT_TRUE(j.contains("nodes") && j.contains("beams") && j.contains("panel_types"));
  EXPECT_FALSE(j.contains("mesh"));
  const std::string s = read(svg);
  EXPECT_EQ(s.rfind("<?xml", 0), 0u);
  EXPECT_NE(s.find("<polygon id=\"panel-0\""), std::string::npos);
  EXPECT_NE(read(*dir_ / "stdout.log").find("fabrication: "), std::string::npos);
  ASSERT_EQ(remesh("--cut-sheets " + dxf.string()), 0);
  EXPECT_NE(read(dxf).find("AC1009"), std::string::npos);
}

TEST_F(CliFabrication, OtherSheetFormatIsAUsageError) {
  EXPECT_EQ(remesh("--cut-sheets " + (*dir_ / "sheets.pdf").string()), 2);
  EXPECT_NE(read(*dir_ / "stdout.log").find(".svg or .dxf"), std::string::npos);
  EXPECT_EQ(remesh("--panels"), 2);
  EXPECT_EQ(remesh("--congruence-tolerance -1 --panels " + (*dir_ / "p.json").string()), 2);
}

TEST_F(CliFabrication, ReportLeavesTheFabricationOut) {
  const fs::path report = *dir_ / "report.json";
  ASSERT_EQ(remesh("--report " + report.string() + " --panels " + (*dir_ / "p.json").string()), 0);
  const nlohmann::json j = nlohmann::json::parse(read(report));
  EXPECT_FALSE(j.contains("panels"));
  EXPECT_TRUE(j["times"].contains("fabricate"));
}

}  // namespace
}  // namespace dupin
