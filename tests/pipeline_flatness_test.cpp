// Flatness to the user's tolerance (planarize stage through the whole pipeline) on generated
// shapes: every face's largest vertex-to-plane distance, recomputed here from the output mesh
// with a plane fit of the test's own, is within 1e-4 of its diameter by default, within 1e-9
// with exact_planes, and within an absolute tolerance in model units at any model scale;
// closeness and structure survive the flattening.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <iostream>
#include <string>

#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

TriMesh make(const std::string& name, int resolution = 40) {
  GeneratorOptions g;
  g.resolution = resolution;
  return generate_shape(name, g);
}

struct FaceFlatness {
  double distance = 0;  //!< largest vertex distance to the least-squares plane
  double diameter = 0;
};

// Least-squares plane through the face's vertices (smallest-eigenvalue direction of the
// covariance), independent of the measure stage's code.
FaceFlatness flatness_of(const PolyMesh& m, int f) {
  const auto& face = m.F[f];
  FaceFlatness r;
  Vec3 c = Vec3::Zero();
  for (int v : face) c += m.V[v];
  c /= double(face.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int v : face) C += (m.V[v] - c) * (m.V[v] - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Vec3 n = es.eigenvectors().col(0);
  for (int v : face) r.distance = std::max(r.distance, std::abs((m.V[v] - c).dot(n)));
  for (int a : face)
    for (int b : face) r.diameter = std::max(r.diameter, (m.V[a] - m.V[b]).norm());
  return r;
}

double worst_relative(const PolyMesh& m) {
  double worst = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const auto fl = flatness_of(m, f);
    if (fl.diameter > 0) worst = std::max(worst, fl.distance / fl.diameter);
  }
  return worst;
}

int degree3_vertices(const PipelineResult& r) {
  const auto& d = r.statistics.structure.interior_vertices_by_degree;
  auto it = d.find(3);
  return it == d.end() ? 0 : it->second;
}

class Flatness : public ::testing::TestWithParam<const char*> {};

}  // namespace

// The default tolerance (1e-4 of each face's diameter) is met on every face, the output stays
// within 0.5 % of the diagonal, and planarization loses no hexagon and no degree-3 node.
TEST_P(Flatness, EveryFaceWithinTheDefaultTolerance) {
  const TriMesh m = make(GetParam());
  PipelineOptions opt;
  const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  opt.stop_after = StopAfter::Reshape;
  const PipelineResult before = run_pipeline(to_poly_mesh(m), opt);
  ASSERT_EQ(r.mesh.F, before.mesh.F);

  const double worst = worst_relative(r.mesh);
  std::cout << GetParam() << ": " << r.mesh.num_faces() << " faces, worst plane distance " << worst
            << " x diameter (before " << worst_relative(before.mesh) << "), Hausdorff "
            << r.statistics.distance.max << " %, " << r.flatness.projection_iterations << " iterations\n";
  EXPECT_LE(worst, 1e-4) << GetParam();
  EXPECT_EQ(r.flatness.faces_above, 0) << GetParam();
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    EXPECT_TRUE(r.within_tolerance[f]) << GetParam() << " face " << f;
    EXPECT_NEAR(r.plane_distance[f], flatness_of(r.mesh, f).distance, 1e-9 * (1 + r.plane_distance[f]));
  }
  EXPECT_LE(r.statistics.distance.max, 0.5) << GetParam() << ": Hausdorff, % of the diagonal";
  EXPECT_GE(r.statistics.structure.faces_by_degree.at(6), before.statistics.structure.faces_by_degree.at(6));
  EXPECT_GE(degree3_vertices(r), degree3_vertices(before));
}

// exact_planes: vertices on the intersections of their faces' planes, every face flat to 1e-9
// of its diameter.
TEST_P(Flatness, ExactPlanesFlatToRoundOff) {
  const TriMesh m = make(GetParam());
  PipelineOptions opt;
  opt.planarize.exact_planes = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  const double worst = worst_relative(r.mesh);
  std::cout << GetParam() << " exact: worst " << worst << " x diameter, " << r.flatness.exact_vertices
            << " vertices on plane intersections, " << r.flatness.exact_ill_conditioned << " ill-conditioned, "
            << r.flatness.exact_over_determined << " over-determined\n";
  EXPECT_LE(worst, 1e-9) << GetParam();
  EXPECT_GT(r.flatness.exact_vertices, 0);
  EXPECT_LE(r.statistics.distance.max, 0.5) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Shapes, Flatness,
                         ::testing::Values("roof", "canopy", "hyperbolic_paraboloid", "torus", "schwarz_p"));

// An absolute tolerance is in model units, whatever the model's size: a roof in millimetres
// (× 1000) and one in kilometres (× 0.001), each asked for flatness to 1e-5 of its diagonal.
TEST(FlatnessUnits, AbsoluteToleranceInModelUnits) {
  for (double scale : {1000.0, 0.001}) {
    TriMesh m = make("roof");
    for (auto& p : m.V) p *= scale;
    PipelineOptions opt;
    opt.planarize.tolerance = 1e-5 * bbox_diagonal(m.V);
    const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
    double worst = 0;
    for (int f = 0; f < r.mesh.num_faces(); ++f) worst = std::max(worst, flatness_of(r.mesh, f).distance);
    std::cout << "roof x " << scale << ": tolerance " << opt.planarize.tolerance << ", worst " << worst << "\n";
    EXPECT_LE(worst, opt.planarize.tolerance) << "scale " << scale;
    EXPECT_DOUBLE_EQ(r.flatness.tolerance, opt.planarize.tolerance);
    EXPECT_LE(r.flatness.max, opt.planarize.tolerance);
    EXPECT_EQ(r.flatness.faces_above, 0);
  }
}

// The soft solver alone stops at the paper's 1 % measure: far from the default tolerance. (This
// is what guided projection changes; it keeps the comparison honest.)
TEST(FlatnessUnits, SoftSolverAloneMissesTheTolerance) {
  const TriMesh m = make("roof");
  PipelineOptions opt;
  opt.planarize.solver = PlanarizeSolver::LocalGlobal;
  const PipelineResult r = run_pipeline(to_poly_mesh(m), opt);
  EXPECT_GT(worst_relative(r.mesh), 1e-3);
  EXPECT_GT(r.flatness.faces_above, 0);
}

// Every face left above the tolerance is named in the warnings by its index in the returned mesh,
// with its plane distance in model units: two components (the second's faces come after the
// first's) in millimetres, flattened by the soft solver alone so that many faces stay above.
TEST(FlatnessUnits, EveryFaceAboveTheToleranceIsWarnedByIndex) {
  TriMesh m = make("roof", 24);
  const int first_vertices = m.num_vertices();
  TriMesh two = m;
  for (const auto& p : m.V) two.V.push_back(p + Vec3(3.0, 0.0, 0.0));
  for (const auto& f : m.F) two.F.push_back({f[0] + first_vertices, f[1] + first_vertices, f[2] + first_vertices});
  for (auto& p : two.V) p *= 1000.0;
  PipelineOptions opt;
  opt.planarize.solver = PlanarizeSolver::LocalGlobal;
  opt.planarize.tolerance = 1e-5 * bbox_diagonal(two.V);
  const PipelineResult r = run_pipeline(to_poly_mesh(two), opt);
  ASSERT_GT(r.flatness.faces_above, 0);
  const std::string head = "planarize: " + std::to_string(r.flatness.faces_above) + " face(s) above the flatness tolerance";
  const auto it = std::find_if(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return w.rfind(head, 0) == 0; });
  ASSERT_NE(it, r.warnings.end()) << "no warning starting with '" << head << "'";
  std::vector<int> listed;
  double previous_ratio = 1e300;
  for (size_t at = it->find("worst first:") + 12; at < it->size();) {
    size_t used = 0;
    const int face = std::stoi(it->substr(at), &used);
    at += used + 2;  // ": "
    const double distance = std::stod(it->substr(at), &used);
    at += used + 2;  // " ("
    const double ratio = std::stod(it->substr(at), &used);
    at += used + 2;  // ")," or ")"
    ASSERT_GE(face, 0);
    ASSERT_LT(face, r.mesh.num_faces());
    EXPECT_FALSE(r.within_tolerance[face]) << "face " << face << " is within the tolerance";
    EXPECT_NEAR(distance, r.plane_distance[face], 1e-2 * r.plane_distance[face]) << "face " << face;
    EXPECT_NEAR(distance, flatness_of(r.mesh, face).distance, 0.05 * distance) << "face " << face;
    EXPECT_NEAR(ratio, r.plane_distance[face] / opt.planarize.tolerance, 1e-2 * ratio) << "face " << face;
    EXPECT_LE(ratio, previous_ratio * (1 + 1e-2)) << "worst first";
    previous_ratio = ratio;
    listed.push_back(face);
  }
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(std::unique(listed.begin(), listed.end()), listed.end()) << "a face listed twice";
  EXPECT_EQ(int(listed.size()), r.flatness.faces_above);
  int second_component = 0;
  for (int f : listed) second_component += f >= r.mesh.num_faces() / 2;
  EXPECT_GT(second_component, 0) << "the second component's faces by their index in the returned mesh";
}

// Above 1,000 faces the warning lists the worst 1,000 and counts the rest, so a large mesh left
// to the soft solver does not return a warning of megabytes.
TEST(FlatnessUnits, TheWarningListsTheWorstThousandFaces) {
  PipelineOptions opt;
  opt.planarize.solver = PlanarizeSolver::LocalGlobal;
  opt.planarize.tolerance = 1e-7;
  opt.compute_distance = false;
  const PipelineResult r = run_pipeline(to_poly_mesh(make("roof", 64)), opt);
  ASSERT_GT(r.flatness.faces_above, 1000);
  const std::string head = "planarize: " + std::to_string(r.flatness.faces_above) + " face(s) above the flatness tolerance";
  const auto it = std::find_if(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return w.rfind(head, 0) == 0; });
  ASSERT_NE(it, r.warnings.end()) << "no warning starting with '" << head << "'";
  // Parentheses: three in the head ("face(s)", the tolerance, the columns), one per listed face, the tail's.
  EXPECT_EQ(std::count(it->begin(), it->end(), '('), 3 + 1000 + 1);
  const std::string tail = "; and " + std::to_string(r.flatness.faces_above - 1000) + " more";
  EXPECT_NE(it->find(tail), std::string::npos) << it->substr(it->size() - std::min<size_t>(it->size(), 200));
  EXPECT_LT(it->size(), 40000u);
}

// exact_planes on a flat plate: every face's plane is the same, so a vertex of two or three faces
// has no point where its planes meet well; it is left where guided projection put it and counted
// as ill-conditioned (the report says why: only the plate's corners, of one face each, move onto
// their plane), and the faces are still flat to round-off.
TEST(FlatnessUnits, ExactPlanesCountTheVerticesWithParallelPlanes) {
  PipelineOptions opt;
  opt.planarize.exact_planes = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(make("plate", 16)), opt);
  std::cout << "plate exact: " << r.flatness.exact_vertices << " vertices on plane intersections, "
            << r.flatness.exact_ill_conditioned << " ill-conditioned, " << r.flatness.exact_over_determined
            << " over-determined, of " << r.mesh.num_vertices() << "\n";
  EXPECT_GT(r.flatness.exact_ill_conditioned, 0.9 * r.mesh.num_vertices());
  EXPECT_LT(r.flatness.exact_vertices, r.flatness.exact_ill_conditioned / 10);
  EXPECT_LE(worst_relative(r.mesh), 1e-9);
}
