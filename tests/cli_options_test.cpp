// `dupin remesh` options: parsed by the API's table and parsers, so a bad value, a bad
// --fixed-vertices item included, is a usage error (exit 2) naming the option.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "generate/generators.h"
#include "io/mesh_io.h"

namespace dupin {
namespace {

namespace fs = std::filesystem;

class CliOptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("dupin_cli_options_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    const TriMesh m = generate_shape("sphere", {.resolution = 8});
    write_mesh((*dir_ / "in.obj").string(), to_poly_mesh(m));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  struct Run {
    int exit_code = -1;
    std::string stderr_text;
  };
  // tpi is the fast method; the options are checked before either runs.
  static Run remesh(const std::string& flags) {
    const fs::path log = *dir_ / "stderr.log";
    const std::string cmd = std::string(DUPIN_BINARY_DIR) + "/cli/dupin remesh " + (*dir_ / "in.obj").string() +
                            " -o " + (*dir_ / "out.obj").string() + " --quiet --method tpi " + flags + " > /dev/null 2> " +
                            log.string();
    const int status = std::system(cmd.c_str());
    Run r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    r.stderr_text = ss.str();
    return r;
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(CliOptions, GoodFixedVerticesRun) { EXPECT_EQ(remesh("--fixed-vertices 0,3,,5").exit_code, 0); }

// It used to exit 4 (std::stoll threw) on a non-number, and read "1e3" as 1.
TEST_F(CliOptions, BadFixedVertexIsAUsageError) {
  for (const char* list : {"1,x", "1,-2", "0,1e3", "1,99999999999"}) {
    const Run r = remesh(std::string("--fixed-vertices ") + list);
    EXPECT_EQ(r.exit_code, 2) << list << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("params.fixed_vertices[1]"), std::string::npos) << r.stderr_text;
  }
}

TEST_F(CliOptions, OutOfRangeValueIsAUsageError) {
  const Run r = remesh("--fairness-weight -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("params.fairness_weight"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(remesh("--sliver-fraction 1").exit_code, 2);
  EXPECT_EQ(remesh("--umbilic-anisotropy 1.5").exit_code, 2);
}

}  // namespace
}  // namespace dupin
