// `dupin` on the command line: remesh options parsed by the API's table and parsers, so a bad
// value, a bad --fixed-vertices item included, is a usage error (exit 2) naming the option; the
// help's ranges, the input formats, a point cloud, and the summary's counts and units.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "api.h"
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
    std::string stdout_text, stderr_text;
  };
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // `dupin ARGS`, its exit code and both outputs.
  static Run run(const std::string& args) {
    const fs::path out = *dir_ / "stdout.log", err = *dir_ / "stderr.log";
    const std::string cmd = std::string(DUPIN_BINARY_DIR) + "/cli/dupin " + args + " > " + out.string() + " 2> " +
                            err.string();
    const int status = std::system(cmd.c_str());
    Run r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.stdout_text = slurp(out);
    r.stderr_text = slurp(err);
    return r;
  }
  // tpi is the fast method; the options are checked before either runs.
  static Run remesh(const std::string& flags, const std::string& input = "in.obj") {
    return run("remesh " + (*dir_ / input).string() + " -o " + (*dir_ / "out.obj").string() + " --quiet --method tpi " +
               flags);
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(CliOptions, GoodFixedVerticesRun) { EXPECT_EQ(remesh("--fixed-vertices 0,3,,5").exit_code, 0); }

// --attractor repeats and reaches the pipeline with --max-panel-diameter (the report has the sizes);
// a malformed one is a usage error.
TEST_F(CliOptions, AttractorsAndPanelDiameterRun) {
  const Run ok = run("remesh " + (*dir_ / "in.obj").string() + " -o " + (*dir_ / "out.obj").string() +
                     " --attractor 0,0,1,0.5,0.5 --attractor 0,0,-1,0.5,0.5 --max-panel-diameter 0.3 --report " +
                     (*dir_ / "report.json").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.stderr_text;
  EXPECT_NE(slurp(*dir_ / "report.json").find("\"faces_above_max\""), std::string::npos);
  const Run bad = remesh("--attractor 0,0,0,0.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("--attractor 0,0,0,0.5"), std::string::npos) << bad.stderr_text;
}

// It used to exit 4 (std::stoll threw) on a non-number, and read "1e3" as 1.
TEST_F(CliOptions, BadFixedVertexIsAUsageError) {
  for (const char* list : {"1,x", "1,-2", "0,1e3", "1,99999999999"}) {
    const Run r = remesh(std::string("--fixed-vertices ") + list);
    EXPECT_EQ(r.exit_code, 2) << list << ": " << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("--fixed-vertices " + std::string(list)), std::string::npos) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find("fixed_vertices[1]"), std::string::npos) << r.stderr_text;
  }
}

// Exit 2 is bad usage, so the message is about the option: its name as typed, the value given
// and its range (it used to say "invalid input", the words of exit 3).
TEST_F(CliOptions, OutOfRangeValueIsAUsageError) {
  const Run r = remesh("--fairness-weight -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("--fairness-weight -1: must be in [0, 1000000]"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("invalid input"), std::string::npos) << r.stderr_text;
  const Run sliver = remesh("--sliver-fraction 1");
  EXPECT_EQ(sliver.exit_code, 2);
  EXPECT_NE(sliver.stderr_text.find("--sliver-fraction 1: must be in [0, 1)"), std::string::npos) << sliver.stderr_text;
  EXPECT_EQ(remesh("--umbilic-anisotropy 1.5").exit_code, 2);
  const Run integer = remesh("--target-faces 2e7");
  EXPECT_EQ(integer.exit_code, 2);
  EXPECT_NE(integer.stderr_text.find("--target-faces 2e7: must be a decimal integer"), std::string::npos)
      << integer.stderr_text;
}

// `--help` gave integer options float bounds ("[1.0, 100000000.0]").
TEST_F(CliOptions, HelpPrintsIntegerRangesAsIntegers) {
  const Run r = run("--help");
  ASSERT_EQ(r.exit_code, 0);
  int integers = 0;
  for (const auto& spec : api::option_specs()) {
    if (spec.type != "integer") continue;
    ++integers;
    std::string flag = "--" + spec.name;
    for (auto& c : flag)
      if (c == '_') c = '-';
    const auto line_at = r.stdout_text.find("  " + flag + " ");
    ASSERT_NE(line_at, std::string::npos) << flag;
    const std::string line = r.stdout_text.substr(line_at, r.stdout_text.find('\n', line_at) - line_at);
    const std::string range = std::to_string(std::llround(spec.min)) + ", " + std::to_string(std::llround(spec.max));
    EXPECT_NE(line.find(range), std::string::npos) << line;
  }
  EXPECT_GE(integers, 3);
  EXPECT_NE(r.stdout_text.find("--max-faces"), std::string::npos);
  EXPECT_NE(r.stdout_text.find("[1, 100000000]"), std::string::npos) << "max_faces' range";
  EXPECT_NE(r.stdout_text.find("2 bad usage"), std::string::npos);
}

// An input whose extension is no mesh format used to be read as OBJ; now it is refused, naming
// the formats there are, before anything is read.
TEST_F(CliOptions, UnknownExtensionIsAUsageError) {
  fs::copy_file(*dir_ / "in.obj", *dir_ / "in.xyz", fs::copy_options::overwrite_existing);
  const Run r = remesh("", "in.xyz");
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("in.xyz"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("unknown mesh format (supported: .obj .off .ply .stl .drc .json)"), std::string::npos)
      << r.stderr_text;
  const Run out = run("remesh " + (*dir_ / "in.obj").string() + " -o " + (*dir_ / "out.xyz").string() + " --quiet");
  EXPECT_EQ(out.exit_code, 2) << out.stderr_text;
  EXPECT_NE(out.stderr_text.find("out.xyz': unknown mesh format"), std::string::npos) << out.stderr_text;
}

// A point cloud is invalid input (exit 3), reported as what it is, not as an empty mesh.
TEST_F(CliOptions, PointCloudSaysItHasNoFaces) {
  std::ofstream(*dir_ / "cloud.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\n";
  const Run r = remesh("", "cloud.obj");
  EXPECT_EQ(r.exit_code, 3) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("has 4 vertices and no faces"), std::string::npos) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("empty"), std::string::npos) << r.stderr_text;
}

// The summary: one count per face type, summing to the faces, and a unit on every distance.
TEST_F(CliOptions, SummaryCountsEveryTypeAndNamesUnits) {
  const Run r = remesh("");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  int distance_lines = 0;
  std::istringstream lines(r.stdout_text);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("distance") == std::string::npos) continue;
    ++distance_lines;
    EXPECT_TRUE(line.find("model units") != std::string::npos || line.find("% of the bbox diagonal") != std::string::npos)
        << line;
  }
  EXPECT_EQ(distance_lines, 2) << r.stdout_text;  // to the input, and the flatness line
  for (const char* t : {"hex_convex", "hex_rectangular", "hex_concave", "pentagon", "heptagon", "polygon", "boundary_cell"})
    EXPECT_NE(r.stdout_text.find(std::string(" ") + t), std::string::npos) << t;
}

// `dupin analyze --features-out` draws the chains the features stage follows, given polylines
// included, as OBJ polylines; a point far from the surface is a usage error naming it. The remesh
// summary has a boundary-cells line on an open surface.
TEST_F(CliOptions, AnalyzeDrawsFeatureChainsAndRemeshCountsBoundaryCells) {
  write_mesh((*dir_ / "dome.obj").string(), to_poly_mesh(generate_shape("dome", {.resolution = 24})));
  const std::string dome = (*dir_ / "dome.obj").string(), chains = (*dir_ / "chains.obj").string();
  const std::string line = " --feature-polylines '[[[-0.8,0,0.1],[0,0,0.5],[0.8,0,0.1]]]'";
  const Run a = run("analyze " + dome + " -o " + (*dir_ / "a.ply").string() + " --features-out " + chains +
                    " --detect-features false" + line);
  ASSERT_EQ(a.exit_code, 0) << a.stderr_text;
  EXPECT_NE(a.stdout_text.find("1 polylines mapped"), std::string::npos) << a.stdout_text;
  const std::string obj = slurp(chains);
  int polylines = 0, vertices = 0;
  std::istringstream lines(obj);
  for (std::string l; std::getline(lines, l);) polylines += l.rfind("l ", 0) == 0, vertices += l.rfind("v ", 0) == 0;
  EXPECT_EQ(polylines, 1) << obj;
  EXPECT_GE(vertices, 10) << obj;  // rim to rim across 24 rings
  const Run far = run("analyze " + dome + " -o " + (*dir_ / "a.ply").string() + " --features-out " + chains +
                      " --feature-polylines '[[[-0.8,0,0.1],[0,0,3]]]'");
  EXPECT_EQ(far.exit_code, 2) << far.stderr_text;
  EXPECT_NE(far.stderr_text.find("feature_polylines[0][1]"), std::string::npos) << far.stderr_text;
  const Run r = remesh("", "dome.obj");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("\nboundary cells "), std::string::npos) << r.stdout_text;
  EXPECT_NE(r.stdout_text.find("distinct shapes"), std::string::npos) << r.stdout_text;
}

}  // namespace
}  // namespace dupin
