// One run with one thread and with two gives the same output, bit for bit: the parallel stages
// (curvature sweep, planarization's local steps and guided projection's per-vertex and per-face
// work, the measure queries) cut their loops by size alone and add their sums in order. Shapes
// with open boundaries (snapped boundary vertices), a closed surface, a crease, and a mesh large
// enough to split every loop into many chunks.
#include <gtest/gtest.h>

#include <string>

#include "core/parallel.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

PipelineResult run(const TriMesh& m, int threads) {
  PipelineOptions opt;
  opt.threads = threads;
  return run_pipeline(to_poly_mesh(m), opt);
}

}  // namespace

class SameWithTwoThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(SameWithTwoThreads, BitForBit) {
  // Plan for two cores even on a one-core machine, so that the second run does use a helper.
  const int cores = parallel_cores();
  set_parallel_cores(2);
  GeneratorOptions g;
  g.resolution = GetParam() == "roof" ? 90 : 40;
  const TriMesh m = generate_shape(GetParam(), g);
  const PipelineResult one = run(m, 1), two = run(m, 2);
  set_parallel_cores(cores);

  ASSERT_EQ(one.mesh.num_vertices(), two.mesh.num_vertices());
  ASSERT_EQ(one.mesh.F, two.mesh.F);
  for (int v = 0; v < one.mesh.num_vertices(); ++v)
    ASSERT_EQ(one.mesh.V[v], two.mesh.V[v]) << GetParam() << ": vertex " << v;
  EXPECT_EQ(one.plane_distance, two.plane_distance);
  EXPECT_EQ(one.surface_distance, two.surface_distance);
  EXPECT_EQ(one.statistics.distance.mean, two.statistics.distance.mean);
  EXPECT_EQ(one.statistics.distance.max, two.statistics.distance.max);
  EXPECT_EQ(one.statistics.distance.rms, two.statistics.distance.rms);
  EXPECT_EQ(one.statistics.planarity_max, two.statistics.planarity_max);
  EXPECT_EQ(one.flatness.projection_iterations, two.flatness.projection_iterations);
  EXPECT_EQ(one.analysis.face_class, two.analysis.face_class);
}

INSTANTIATE_TEST_SUITE_P(Shapes, SameWithTwoThreads,
                         ::testing::Values("roof", "canopy", "torus", "folded_plate", "hyperbolic_paraboloid"));
