// Scaling protocol on real geometry (see scaling_real.h). Every size runs in a forked child, so
// its peak RSS is its own.
#include "scaling_real.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_util.h"
#include "generate/generators.h"
#include "io/mesh_io.h"
#include "memory_estimate.h"
#include "pipeline.h"
#include "request.h"

namespace dupin::bench {
namespace {

// The stages of a Dupin run, in order, as PipelineResult::times names them.
const char* const kStages[] = {"validate", "features", "curvature", "metric", "curvature_shape", "field",
                               "param",    "extract",  "reshape",   "planarize", "measure"};
constexpr int kNumStages = sizeof kStages / sizeof kStages[0];

struct SizeRow {
  int triangles = 0;
  double seconds[kNumStages] = {};
  double total = 0;
  double peak_mb = 0, estimate_mb = 0;
  bool ok = false;
};

// One run in a child; the row comes back through a pipe (the child's stdout carries nothing).
SizeRow run_size(const TriMesh& m) {
  SizeRow row;
  row.triangles = m.num_faces();
  int fds[2];
  if (pipe(fds) != 0) return row;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    SizeRow out = row;
    try {
      api::RemeshRequest request;
      request.mesh = to_poly_mesh(m);
      out.estimate_mb = double(server::pipeline_estimate(request)) / double(server::kMiB);
      const auto t0 = std::chrono::steady_clock::now();
      const PipelineResult r = run_pipeline(request.mesh, request.options);
      out.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const auto& t : r.times)
        for (int s = 0; s < kNumStages; ++s)
          if (t.stage == kStages[s]) out.seconds[s] += t.seconds;
      out.peak_mb = double(peak_rss_mb());
      out.ok = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "scaling-real: %d triangles failed: %s\n", row.triangles, e.what());
    }
    if (write(fds[1], &out, sizeof out) != sizeof out) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  if (read(fds[0], &row, sizeof row) != sizeof row) row.ok = false;
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) row.ok = false;
  return row;
}

}  // namespace

void print_real_scaling(const std::filesystem::path& meshes, const std::string& mesh_name, long max_triangles) {
  std::filesystem::path file;
  for (const char* ext : {".obj", ".off", ".ply", ".stl"})
    if (std::filesystem::exists(meshes / (mesh_name + ext))) file = meshes / (mesh_name + ext);
  if (file.empty()) {
    std::printf("\n(skipping the real-geometry scaling: %s not found in %s)\n", mesh_name.c_str(), meshes.string().c_str());
    return;
  }
  const TriMesh base = validate_mesh(read_mesh(file.string()), {}).mesh;
  std::printf("\n### Scaling on real geometry (%s, Loop-subdivided; seconds per stage, one thread)\n\n", mesh_name.c_str());
  std::printf("| #tri |");
  for (const char* s : kStages) std::printf(" %s |", s);
  std::printf(" total | peak MB | estimate MB | estimate / peak |\n|---:|");
  for (int s = 0; s < kNumStages; ++s) std::printf("---:|");
  std::printf("---:|---:|---:|---:|\n");
  std::vector<SizeRow> rows;
  for (int level = 0; long(base.num_faces()) << (2 * level) <= max_triangles; ++level) {
    if ((long(base.num_faces()) << (2 * level)) < 40000) continue;
    const SizeRow row = run_size(loop_subdivide(base, level));
    if (!row.ok) {
      std::printf("| %d | failed (see stderr) |\n", row.triangles);
      continue;
    }
    std::printf("| %d |", row.triangles);
    for (double t : row.seconds) std::printf(" %.3f |", t);
    std::printf(" %.3f | %.0f | %.0f | %.2f |\n", row.total, row.peak_mb, row.estimate_mb, row.estimate_mb / row.peak_mb);
    std::fflush(stdout);
    rows.push_back(row);
  }
  if (rows.size() < 2) return;
  std::vector<double> n;
  for (const auto& r : rows) n.push_back(r.triangles);
  std::printf("| exponent |");
  for (int s = 0; s < kNumStages; ++s) {
    std::vector<double> t;
    for (const auto& r : rows) t.push_back(r.seconds[s]);
    std::printf(" %.2f |", growth_exponent(n, t));
  }
  std::vector<double> total, peak;
  for (const auto& r : rows) total.push_back(r.total), peak.push_back(r.peak_mb);
  std::printf(" %.2f | %.2f | | |\n", growth_exponent(n, total), growth_exponent(n, peak));
}

}  // namespace dupin::bench
