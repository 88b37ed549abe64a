// Planarization (stage 8) on noisy centroid duals of a sphere, torus, cylinder and hyperbolic
// paraboloid: target planarity reached, vertices stay on the surface and boundary, one
// factorisation per phase.
#include <gtest/gtest.h>

#include <iostream>

#include "core/errors.h"
#include "measure/measure.h"
#include "planarize/planarize.h"
#include "planarize_test_util.h"

using namespace dupin;
using namespace dupin::planarize_test;

namespace {

void check_result(const Shape& s, const PlanarizeResult& r, const PlanarizeOptions& opt) {
  const auto& rep = r.report;
  std::cout << s.name << (opt.method == PlanarizeMethod::Plane ? " plane" : " quad_runs") << ": "
            << s.dual.num_faces() << " faces, " << rep.iterations << " iterations (" << rep.strict_iterations
            << " strict), " << rep.factorizations << " factorisations, " << rep.seconds * 1e3
            << " ms (" << rep.cpu_seconds * 1e3 << " ms CPU), planarity max " << rep.max_planarity_before << " -> " << rep.max_planarity_after
            << " %, mean " << rep.mean_planarity_before << " -> " << rep.mean_planarity_after
            << " %, max surface distance " << rep.max_surface_distance << "\n";
  ASSERT_EQ(r.mesh.F, s.dual.F);
  ASSERT_EQ(r.planarity_after.size(), s.dual.F.size());
  EXPECT_TRUE(rep.reached_target);
  EXPECT_EQ(rep.factorizations, rep.strict_iterations > 0 ? 2 : 1);
  double max_p = 0, mean_p = 0;
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    double p = measure_face_planarity(r.mesh, f).mean_percent;
    EXPECT_NEAR(p, r.planarity_after[f], 1e-9);
    EXPECT_LT(p, 1.0) << s.name << " face " << f;
    max_p = std::max(max_p, p);
    mean_p += p / r.mesh.num_faces();
  }
  EXPECT_NEAR(max_p, rep.max_planarity_after, 1e-9);
  EXPECT_LE(mean_p, 0.1) << s.name;
  // Vertices on the input surface (0.5 % of the unit bbox diagonal).
  double max_d = 0;
  for (const auto& v : r.mesh.V) max_d = std::max(max_d, distance_to_surface(s.reference, v));
  EXPECT_LT(max_d, 0.005) << s.name;
  EXPECT_NEAR(max_d, rep.max_surface_distance, 1e-9);
  // Boundary vertices on the input boundary polyline.
  auto segs = boundary_segments(s.reference);
  for (int v : boundary_vertices(r.mesh)) EXPECT_LT(distance_to_segments(segs, r.mesh.V[v]), 1e-12) << s.name << " vertex " << v;
}

class PlanarizeShapes : public ::testing::TestWithParam<PlanarizeMethod> {};

}  // namespace

// Every face below 1 % (the accepted limit), mean ≤ 0.1 %, vertices within 0.5 % of the bbox
// diagonal of the input surface, boundary vertices on the input boundary polyline.
TEST_P(PlanarizeShapes, ReachesTargetOnSurface) {
  for (const auto& s : test_shapes()) {
    PlanarizeOptions opt;
    opt.method = GetParam();
    auto r = planarize(s.dual, s.reference, opt);
    check_result(s, r, opt);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, PlanarizeShapes,
                         ::testing::Values(PlanarizeMethod::Plane, PlanarizeMethod::QuadRuns));

// Without the strict phase the matrix is factorised exactly once however many iterations run.
TEST(Planarize, OneFactorisationWithoutStrictPhase) {
  const auto shapes = test_shapes();
  const auto& s = shapes[0];
  PlanarizeOptions opt;
  opt.strict_phase = false;
  opt.max_iterations = 30;
  auto r = planarize(s.dual, s.reference, opt);
  EXPECT_GT(r.report.iterations, 5);
  EXPECT_EQ(r.report.factorizations, 1);
  EXPECT_EQ(r.report.strict_iterations, 0);
  EXPECT_LT(r.report.max_planarity_after, r.report.max_planarity_before);
}

// Plain local/global (no acceleration, one phase, closed surface so no boundary projection)
// never raises the energy it minimises.
TEST(Planarize, PlainLocalGlobalDecreasesEnergy) {
  const auto shapes = test_shapes();
  for (int i : {0, 1}) {  // sphere, torus: closed
    const auto& s = shapes[i];
    PlanarizeOptions opt;
    opt.strict_phase = false;
    opt.anderson_depth = 0;
    opt.max_iterations = 20;
    auto r = planarize(s.dual, s.reference, opt);
    EXPECT_LT(r.report.energy, r.report.energy_before) << s.name;
    EXPECT_EQ(r.report.anderson_rejections, 0);
    for (size_t k = 1; k < r.report.mean_history.size(); ++k)
      EXPECT_LE(r.report.mean_history[k], r.report.mean_history[0]) << s.name << " iteration " << k;
  }
}

// Plane and QuadRuns side by side (printed for the benchmark notes); both converge.
TEST(Planarize, CompareMethods) {
  for (const auto& s : test_shapes()) {
    PlanarizeOptions plane, runs;
    runs.method = PlanarizeMethod::QuadRuns;
    auto a = planarize(s.dual, s.reference, plane);
    auto b = planarize(s.dual, s.reference, runs);
    std::cout << s.name << ": plane " << a.report.iterations << " it, max " << a.report.max_planarity_after
              << " %, mean " << a.report.mean_planarity_after << " %, " << a.report.cpu_seconds * 1e3
              << " ms CPU | quad_runs " << b.report.iterations << " it, max " << b.report.max_planarity_after
              << " %, mean " << b.report.mean_planarity_after << " %, " << b.report.cpu_seconds * 1e3 << " ms CPU\n";
    EXPECT_TRUE(a.report.reached_target) << s.name;
    EXPECT_TRUE(b.report.reached_target) << s.name;
  }
}
