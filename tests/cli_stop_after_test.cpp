// `dupin remesh --stop-after reshape|extract`: the command writes the unplanarized mesh,
// with the planarized one's faces, so a person can compare the two.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "measure/measure.h"
#include "pipeline.h"

namespace dupin {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  PolyMesh mesh;
  nlohmann::json report;
};

class CliStopAfter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("dupin_cli_stop_after_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    // Hyperbolic paraboloid: reshaping makes its hexagons concave, so every stage moves vertices.
    const TriMesh m = make_hyperbolic_paraboloid(1.0, 24);
    write_mesh((*dir_ / "in.obj").string(), to_poly_mesh(m));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static CliRun remesh(const std::string& name, const std::string& flags) {
    const fs::path out = *dir_ / (name + ".obj"), rep = *dir_ / (name + ".json");
    const std::string cmd = std::string(DUPIN_BINARY_DIR) + "/cli/dupin remesh " + (*dir_ / "in.obj").string() +
                            " -o " + out.string() + " --report " + rep.string() + " --quiet " + flags +
                            " > " + (*dir_ / (name + ".log")).string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    CliRun r;
    r.mesh = read_mesh(out.string());
    std::ifstream in(rep);
    in >> r.report;
    return r;
  }
  static inline fs::path* dir_ = nullptr;
};

double max_planarity(const PolyMesh& m) {
  double mx = 0;
  for (const auto& f : measure_planarity(m)) mx = std::max(mx, f.mean_percent);
  return mx;
}

double mean_planarity(const PolyMesh& m) {
  double sum = 0;
  for (const auto& f : measure_planarity(m)) sum += f.mean_percent;
  return m.num_faces() ? sum / m.num_faces() : 0.0;
}

double max_vertex_move(const PolyMesh& a, const PolyMesh& b) {
  double mx = 0;
  for (int v = 0; v < a.num_vertices(); ++v) mx = std::max(mx, (a.V[v] - b.V[v]).norm());
  return mx;
}

TEST_F(CliStopAfter, ReshapeWritesTheUnplanarizedMesh) {
  const CliRun done = remesh("done", "");
  const CliRun reshaped = remesh("reshape", "--stop-after reshape");
  const CliRun extracted = remesh("extract", "--stop-after extract");
  const PolyMesh &d = done.mesh, &r = reshaped.mesh, &e = extracted.mesh;

  // Same faces, vertex for vertex: planarization and reshaping only move vertices.
  ASSERT_EQ(r.num_faces(), d.num_faces());
  ASSERT_EQ(r.num_vertices(), d.num_vertices());
  EXPECT_EQ(r.F, d.F);
  EXPECT_EQ(e.F, d.F);

  // The reshaped mesh is not yet planar; the finished one is (the 1 % max and 0.1 % mean targets).
  const double pr = max_planarity(r), pd = max_planarity(d), mr = mean_planarity(r), md = mean_planarity(d);
  std::cout << "planarity max/mean %: reshaped " << pr << " / " << mr << ", done " << pd << " / " << md << "\n";
  EXPECT_LE(pd, 1.0 + 1e-6);
  EXPECT_LE(md, 0.1 + 1e-6);
  EXPECT_GT(pr, pd);
  EXPECT_GT(mr, 2 * md);
  // The surface spans [-1, 1]²: moves are relative to that size.
  EXPECT_GT(max_vertex_move(r, d), 1e-3) << "planarization moved nothing";
  EXPECT_GT(max_vertex_move(e, r), 1e-3) << "reshaping moved nothing";

  // The reports say which stages ran.
  EXPECT_TRUE(done.report["times"].contains("planarize"));
  EXPECT_FALSE(reshaped.report["times"].contains("planarize"));
  EXPECT_TRUE(reshaped.report["times"].contains("reshape"));
  EXPECT_FALSE(extracted.report["times"].contains("reshape"));

  // The file is the pipeline's own stop-after-reshape result (OBJ keeps full precision).
  PipelineOptions opt;
  opt.stop_after = StopAfter::Reshape;
  const PipelineResult in_process = run_pipeline(read_mesh((*dir_ / "in.obj").string()), opt);
  ASSERT_EQ(in_process.mesh.num_vertices(), r.num_vertices());
  EXPECT_LT(max_vertex_move(in_process.mesh, r), 1e-12);
}

}  // namespace
}  // namespace dupin
