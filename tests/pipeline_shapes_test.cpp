// End to end: on every generated shape the final PHex mesh is manifold,
// watertight where the input is, every face below 1 % planarity, Hausdorff < 0.5 % of the bbox
// diagonal, and the structure is hex-dominant.
#include <gtest/gtest.h>

#include <algorithm>

#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

struct Shape {
  const char* name;
  TriMesh mesh;
  int boundary_loops;
  int euler;
};

class PipelineShapes : public ::testing::TestWithParam<const char*> {};

TriMesh make(const std::string& name) {
  GeneratorOptions g;
  g.resolution = 48;  // 1.7k–7k triangles: fine enough for 0.5 % Hausdorff at the default hex count
  return generate_shape(name, g);
}

}  // namespace

TEST_P(PipelineShapes, PlanarManifoldCloseHexDominant) {
  TriMesh m = make(GetParam());
  TriTopology t = build_topology(m);
  PipelineOptions opt;
  PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  const auto& s = r.statistics;
  EXPECT_TRUE(s.structure.manifold);
  EXPECT_EQ(s.structure.boundary_loops, int(t.boundary_loops.size())) << "watertight where the input is";
  EXPECT_EQ(s.structure.euler_characteristic, euler_characteristic(m, t));
  EXPECT_LT(s.planarity_max, 1.0) << "every face below 1 % planarity";
  EXPECT_LT(s.distance.max, 0.5) << "Hausdorff below 0.5 % of the bbox diagonal";
  int hex = s.structure.faces_by_degree.count(6) ? s.structure.faces_by_degree.at(6) : 0;
  EXPECT_GT(hex, 0.6 * s.structure.num_faces) << "hex-dominant";
  // Away from the boundary every non-hexagon is a singular cell (a cone of the field), unless
  // the map flipped somewhere: fill faces cover those triangles (monkey saddle at this size).
  const bool flipped = std::any_of(r.warnings.begin(), r.warnings.end(),
                                   [](const std::string& w) { return w.find("flipped") != std::string::npos; });
  if (!flipped) {
    EXPECT_EQ(s.structure.num_interior_non_hex, r.num_singularities)
        << s.structure.num_interior_faces << " interior faces";
  }
  ASSERT_EQ(r.planarity.size(), r.mesh.F.size());
  ASSERT_EQ(r.face_type.size(), r.mesh.F.size());
  ASSERT_EQ(r.planarity_before.size(), r.mesh.F.size());
  ASSERT_EQ(r.surface_distance.size(), r.mesh.F.size());
  EXPECT_NEAR(*std::max_element(r.surface_distance.begin(), r.surface_distance.end()), s.distance.max_out_to_in, 1e-12)
      << "the farthest panel is the one-sided Hausdorff distance";
}

INSTANTIATE_TEST_SUITE_P(Generated, PipelineShapes,
                         ::testing::Values("sphere", "ellipsoid", "torus", "cylinder", "hyperbolic_paraboloid",
                                           "roof", "canopy", "monkey_saddle", "schwarz_p"));

TEST(Pipeline, FineSphereHasTheTopologicalMinimumOfSingularities) {
  // A sphere is umbilic everywhere: its principal directions are noise. With the near-umbilic
  // guard the field is free there and takes the minimum, 12 pentagons (+1/6 each, χ = 2);
  // aligning to the noise (the paper's rule, umbilic_anisotropy = 0) scatters many more.
  for (int resolution : {64, 100}) {  // 5,120 (icosphere) and 12,500 triangles
    const TriMesh m = make_sphere(1.0, resolution);
    PipelineOptions opt;
    const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
    const auto& deg = r.statistics.structure.faces_by_degree;
    EXPECT_EQ(r.num_singularities, 12) << resolution;
    EXPECT_EQ(deg.count(5) ? deg.at(5) : 0, 12) << resolution;
    EXPECT_LT(r.statistics.planarity_max, 1.0) << resolution;
    opt.metric.umbilic_anisotropy = 0;
    const PipelineResult paper = run_pipeline(to_poly_mesh(m), opt);
    EXPECT_GT(paper.num_singularities, 24) << resolution;
  }
}

TEST(Pipeline, BigPanelsBecomePlanar) {
  // 53 hexagons on an 864-triangle canopy and 96 on a Schwarz P cell: a planar panel this big
  // stands off the surface by more than the absolute 0.5 % distance limit. Two things give it
  // room: the limit's share of the edge length, and holding the vertices that reach the limit
  // on it while the others go on flattening. With neither, the panels stay bent (the soft
  // solver alone, at least ten times the held result's worst face).
  for (const char* name : {"canopy", "schwarz_p"}) {
    GeneratorOptions g;
    g.resolution = 24;
    const TriMesh m = generate_shape(name, g);
    PipelineOptions opt;
    opt.target_faces = std::string(name) == "canopy" ? 53 : 96;
    const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
    EXPECT_LT(r.statistics.planarity_max, 1.0) << name;
    EXPECT_LT(r.statistics.distance.max, 2.0) << name << ": Hausdorff, % of the diagonal";
    opt.planarize.max_surface_distance_edge_fraction = 0;
    const PipelineResult held = run_pipeline(to_poly_mesh(m), opt);
    EXPECT_LT(held.statistics.planarity_max, 1.0) << name;
    opt.planarize.hold_at_distance_limit = false;
    // Without holding, both solvers stop at the limit: guided projection starts from the soft
    // solver's compromise there, never ends worse, and names the faces it could not flatten.
    const PipelineResult absolute = run_pipeline(to_poly_mesh(m), opt);
    if (absolute.flatness.faces_above > 0) { EXPECT_FALSE(absolute.warnings.empty()) << name; }
    opt.planarize.solver = PlanarizeSolver::LocalGlobal;
    const PipelineResult soft = run_pipeline(to_poly_mesh(m), opt);
    EXPECT_GT(soft.statistics.planarity_max, 10 * held.statistics.planarity_max) << name;
    EXPECT_LE(absolute.flatness.max_relative, soft.flatness.max_relative) << name;
  }
}

TEST(Pipeline, TpiIsPlanarDual) {
  TriMesh m = make("sphere");
  PipelineOptions opt;
  opt.method = Method::Tpi;
  PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  EXPECT_LT(r.statistics.planarity_max, 1e-6);
  EXPECT_EQ(r.statistics.structure.euler_characteristic, 2);
  EXPECT_EQ(r.mesh.num_faces(), m.num_vertices());
}

// A hex size that is most of the model is said in the result, with a size that fits; a
// fitting one is not.
TEST(Pipeline, AHexSizeThatIsMostOfTheModelIsWarnedAbout) {
  GeneratorOptions g;
  g.resolution = 16;
  const PolyMesh roof = to_poly_mesh(generate_shape("roof", g));
  Vec3 mn = roof.V[0], mx = roof.V[0];
  for (const Vec3& p : roof.V) mn = mn.cwiseMin(p), mx = mx.cwiseMax(p);
  const double diagonal = (mx - mn).norm();
  auto warned = [&](double hex_size) {
    PipelineOptions opt;
    opt.hex_size = hex_size;
    opt.method = Method::Tpi;  // the warning comes before any stage: the fast method suffices
    const PipelineResult r = run_pipeline(roof, opt);
    return std::any_of(r.warnings.begin(), r.warnings.end(),
                       [](const std::string& w) { return w.find("of the model's bounding-box diagonal") != std::string::npos; });
  };
  EXPECT_TRUE(warned(0.5 * diagonal));
  EXPECT_FALSE(warned(0.05 * diagonal));
}

// Stage 9's summary does not depend on compute_distance (the driver used to re-add p / n by hand
// without it, which rounds differently): the server's X-Dupin-Planarity-Mean sends it as is.
TEST(Pipeline, PlanarityMeanIsTheSameWithoutDistance) {
  const PolyMesh in = to_poly_mesh(make("torus"));
  PipelineOptions opt;
  opt.method = Method::Tpi;
  const PipelineResult with = run_pipeline(in, opt);
  opt.compute_distance = false;
  const PipelineResult without = run_pipeline(in, opt);
  ASSERT_EQ(with.planarity, without.planarity);
  double sum = 0;
  for (double p : with.planarity) sum += p;
  EXPECT_EQ(with.statistics.planarity_mean, sum / double(with.planarity.size()));
  EXPECT_EQ(without.statistics.planarity_mean, with.statistics.planarity_mean);
  EXPECT_EQ(without.statistics.planarity_max, with.statistics.planarity_max);
  EXPECT_EQ(without.statistics.fraction_planar, with.statistics.fraction_planar);
  EXPECT_EQ(with.surface_distance.size(), with.planarity.size());
  EXPECT_TRUE(without.surface_distance.empty());
}

TEST(Pipeline, ModelUnitsAreRestored) {
  TriMesh m = make("sphere");
  for (auto& p : m.V) p = p * 250.0 + Vec3(1000, -20, 5);
  PipelineOptions opt;
  opt.method = Method::Tpi;
  PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  for (auto& p : r.mesh.V) EXPECT_NEAR((p - Vec3(1000, -20, 5)).norm(), 250.0, 2.5);
}

TEST(Pipeline, SeveralComponentsAreRemeshedAndMerged) {
  TriMesh a = make("sphere"), b = make("sphere");
  PolyMesh p = to_poly_mesh(a);
  for (auto& v : b.V) p.V.push_back(v + Vec3(5, 0, 0));
  for (auto& f : b.F) p.F.push_back({f[0] + a.num_vertices(), f[1] + a.num_vertices(), f[2] + a.num_vertices()});
  PipelineOptions opt;
  opt.method = Method::Tpi;
  PipelineResult r = run_pipeline(p, opt);
  EXPECT_EQ(r.validation.components, 2);
  EXPECT_EQ(r.statistics.structure.euler_characteristic, 4);
  EXPECT_EQ(r.mesh.num_faces(), 2 * a.num_vertices());
}

TEST(Pipeline, CancelTokenStopsTheRun) {
  TriMesh m = make("torus");
  CancelToken token;
  token.cancel();
  EXPECT_THROW(run_pipeline(to_poly_mesh(m), {}, {}, &token), Cancelled);
}

TEST(Pipeline, BadOptionNamesTheField) {
  PipelineOptions opt;
  opt.metric.a = -1;
  try {
    validate_options(opt);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "params.a");
  }
}

TEST(Pipeline, Deterministic) {
  TriMesh m = make("roof");
  PipelineResult r1 = run_pipeline(to_poly_mesh(m), {});
  PipelineResult r2 = run_pipeline(to_poly_mesh(m), {});
  ASSERT_EQ(r1.mesh.V.size(), r2.mesh.V.size());
  ASSERT_EQ(r1.mesh.F, r2.mesh.F);
  for (size_t i = 0; i < r1.mesh.V.size(); ++i) EXPECT_EQ(r1.mesh.V[i], r2.mesh.V[i]);
}

// The remesh report carries the input's curvature analysis (what `dupin analyze` shows).
TEST(Pipeline, ReportsInputCurvatureAnalysis) {
  GeneratorOptions g;
  g.resolution = 48;
  g.radius = 2.0;
  TriMesh m = generate_shape("cylinder", g);
  PipelineResult r = run_pipeline(to_poly_mesh(m), {});
  const auto& a = r.analysis;
  ASSERT_EQ(int(a.face_class.size()), m.num_faces());
  ASSERT_EQ(int(a.d_max.size()), m.num_faces());
  int parabolic = 0;
  double kmax = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    parabolic += a.face_class[f] == CurvatureClass::Parabolic;
    kmax += a.k_max[f] / m.num_faces();
  }
  EXPECT_GT(parabolic, 0.9 * m.num_faces());
  EXPECT_NEAR(kmax, 1.0 / g.radius, 0.05 / g.radius) << "curvature in model units";
}
