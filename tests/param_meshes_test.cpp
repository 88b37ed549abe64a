// Field + seamless parametrization over the shared data meshes (../shared/data/meshes): the
// exactness invariants on real inputs, and the benchmark table printed to stdout
// (field ms, param ms, rounding iterations, #singularities, #flips).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "io/mesh_io.h"
#include "io/validate.h"
#include "param_test_util.h"

using namespace dupin;
using namespace dupin::testing;
namespace fs = std::filesystem;

TEST(ParamMeshes, DataMeshesAreExactlySeamless) {
  const fs::path dir = fs::path(DUPIN_SOURCE_DIR) / ".." / "shared" / "data" / "meshes";
  // The real meshes are not part of the repository (param_shapes_test covers generated ones).
  if (!fs::is_directory(dir)) GTEST_SKIP() << "shared meshes not found at " << dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension().string();
    if (ext == ".off" || ext == ".obj") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  std::printf("| mesh | F | χ | field ms | param ms | #sing (+/−) | ints | rounds | #flips | dist mean | cut edges | align° ell/par/hyp/hard |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    ValidatedMesh v = validate_mesh(read_mesh(path.string()));
    StageInput in = make_real_input(v.mesh);
    const int chi = euler_characteristic(in.mesh, in.topo);
    double t0 = cpu_ms();
    FieldResult fr = run_field(in);
    const double ms_field = (cpu_ms() - t0);
    t0 = cpu_ms();
    ParamResult p = compute_seamless_param(in.mesh, in.topo, in.metric, in.shape, fr, {});
    const double ms_param = (cpu_ms() - t0);
    const auto& rep = fr.report;
    std::printf("| %s | %d | %d | %.0f | %.0f | %zu (%d/%d) | %d | %d | %d | %.3f | %d | %.1f/%.1f/%.1f/%.1f |\n",
                path.filename().string().c_str(), in.mesh.num_faces(), chi, ms_field, ms_param,
                fr.singularities.size(), fr.report.num_positive, fr.report.num_negative,
                p.report.num_integer_unknowns, p.report.rounding_iterations,
                p.report.flipped_triangles, p.report.mean_distortion, p.report.num_cut_edges,
                rep.mean_alignment_error_deg[1], rep.mean_alignment_error_deg[2],
                rep.mean_alignment_error_deg[3], rep.mean_alignment_error_hard_deg);
    std::fflush(stdout);
    if (in.topo.boundary_loops.empty()) { EXPECT_EQ(fr.report.index_sum_sixths, 6 * chi); }
    std::string first;
    EXPECT_EQ(count_seam_violations(in.mesh, in.topo, p, &first), 0) << first;
    EXPECT_EQ(p.report.seam_residual, 0.0);
    std::vector<uint8_t> sing(in.mesh.num_vertices(), 0);
    for (const auto& s : p.singularities) sing[s.vertex] = 1;
    for (int f = 0; f < in.mesh.num_faces(); ++f)
      for (int i = 0; i < 3; ++i)
        if (sing[in.mesh.F[f][i]]) {
          EXPECT_EQ(p.uv[f][i].x(), std::round(p.uv[f][i].x()));
          EXPECT_EQ(p.uv[f][i].y(), std::round(p.uv[f][i].y()));
        }
    // Flips only near singularities: a small fraction of the faces.
    EXPECT_LE(p.report.flipped_triangles, std::max(10, in.mesh.num_faces() / 100));
  }
}
