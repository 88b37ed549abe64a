// The admission estimate against the memory a whole run takes: in a child process (its peak
// resident memory is the run's own), generated roofs of 2k to 21k triangles at the default and at
// a sparse and a dense output, each within a quarter of the estimate. Under the sanitizers the
// allocator's shadow and quarantine multiply the peak (scripts/sanitize.sh leaves it out).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "generate/generators.h"
#include "memory_estimate.h"
#include "pipeline.h"

using namespace dupin;

namespace {

// Peak resident memory (bytes) of run_pipeline on `r` in a child; 0 when the child failed.
double peak_of_run(const api::RemeshRequest& r) {
  int fd[2];
  if (pipe(fd) != 0) return 0;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    double peak = 0;
    try {
      const PipelineResult result = run_pipeline(r.mesh, r.options);
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      peak = result.statistics.structure.num_faces > 0 ? double(u.ru_maxrss) * 1024 : 0;
    } catch (...) {
    }
    if (write(fd[1], &peak, sizeof peak) != sizeof peak) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  double peak = 0;
  if (read(fd[0], &peak, sizeof peak) != sizeof peak) peak = 0;
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? peak : 0;
}

}  // namespace

TEST(ServerMemoryPeak, EstimateIsWithinAQuarterOfThePeak) {
  struct Case {
    int resolution;
    double faces_per_triangle;  // 0: the default count
  };
  for (const Case c : {Case{32, 0}, Case{64, 0}, Case{96, 0}, Case{64, 0.1}, Case{64, 1.0}}) {
    GeneratorOptions g;
    g.resolution = c.resolution;
    api::RemeshRequest r;
    r.mesh = to_poly_mesh(generate_shape("roof", g));
    r.options.threads = 1;
    if (c.faces_per_triangle > 0) r.options.target_faces = int(c.faces_per_triangle * double(r.mesh.num_faces()));
    const double estimate = double(server::pipeline_estimate(r)), peak = peak_of_run(r);
    ASSERT_GT(peak, 0) << "resolution " << c.resolution;
    std::printf("%d triangles, %g faces per triangle: estimate %.0f MB, peak %.0f MB (%.2f)\n", r.mesh.num_faces(),
                c.faces_per_triangle, estimate / 1048576, peak / 1048576, estimate / peak);
    EXPECT_GE(estimate / peak, 0.75) << r.mesh.num_faces() << " triangles, estimate " << estimate / 1048576 << " MB, peak "
                                     << peak / 1048576 << " MB";
    EXPECT_LE(estimate / peak, 1.25) << r.mesh.num_faces() << " triangles, estimate " << estimate / 1048576 << " MB, peak "
                                     << peak / 1048576 << " MB";
  }
}
