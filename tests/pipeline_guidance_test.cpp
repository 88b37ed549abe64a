// Size guidance end to end: the cells follow an attractor and a size field, the parametrization
// stays seamless and unflipped, and panels above max_panel_diameter are planned away or reported.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/errors.h"
#include "generate/generators.h"
#include "param_test_util.h"
#include "pipeline.h"

using namespace dupin;

namespace {

// The roof's lattice flattened: a plate on [−1, 1]² with near-equilateral triangles.
TriMesh flat_plate(int n) {
  TriMesh m = make_roof(1.0, n);
  for (auto& p : m.V) p.z() = 0;
  return m;
}

Vec3 centroid(const PolyMesh& m, int f) {
  Vec3 c = Vec3::Zero();
  for (int v : m.F[f]) c += m.V[v];
  return c / double(m.F[f].size());
}

double diameter(const PolyMesh& m, int f) {
  double d = 0;
  for (int a : m.F[f])
    for (int b : m.F[f]) d = std::max(d, (m.V[a] - m.V[b]).norm());
  return d;
}


// Diameter of the regular hexagon of the face's area (A = 3√3/8 · D²): the cell's size whatever its
// shape. A direction field that does not turn cannot shrink cells around a point without shearing
// them, so the vertex-to-vertex diameter is checked more loosely.
double cell_diameter(const PolyMesh& m, int f) {
  Vec3 n = Vec3::Zero();
  const auto& F = m.F[f];
  for (size_t i = 0; i < F.size(); ++i) n += m.V[F[i]].cross(m.V[F[(i + 1) % F.size()]]);
  return std::sqrt(0.5 * n.norm() / (3 * std::sqrt(3.0) / 8));
}

bool is_hexagon(FaceType t) {
  return t == FaceType::HexConvex || t == FaceType::HexRectangular || t == FaceType::HexConcave;
}

// Interior hexagons' share of the interior faces, and degree-3 share of the interior vertices.
void expect_hex_dominant(const PipelineResult& r) {
  int interior = 0, hex = 0;
  for (FaceType t : r.face_type) {
    interior += t != FaceType::BoundaryCell;
    hex += is_hexagon(t);
  }
  ASSERT_GT(interior, 0);
  EXPECT_GE(double(hex) / interior, 0.9) << hex << " of " << interior;
  int vertices = 0;
  for (auto [d, n] : r.statistics.structure.interior_vertices_by_degree) vertices += n;
  const auto& by_degree = r.statistics.structure.interior_vertices_by_degree;
  const int deg3 = by_degree.count(3) ? by_degree.at(3) : 0;
  EXPECT_GE(double(deg3) / vertices, 0.9) << deg3 << " of " << vertices;
}

bool has_flip_warning(const PipelineResult& r) {
  for (const auto& w : r.warnings)
    if (w.find("flipped parametrization") != std::string::npos) return true;
  return false;
}

}  // namespace

// A point attractor (factor 0.5, linear over radius R): the mean interior hexagon's cell diameter in
// distance bins follows hex_size × (0.5 + 0.5 d / R) within 10 % (vertex-to-vertex within 25 %).
TEST(Guidance, CellsFollowAPointAttractor) {
  const double D = 0.12, R = 1.0;
  PipelineOptions opt;
  opt.hex_size = D;
  opt.guidance.attractors = {{.points = {Vec3(0, 0, 0)}, .radius = R, .falloff = Falloff::Linear, .factor = 0.5}};
  const PipelineResult r = run_pipeline(to_poly_mesh(flat_plate(72)), opt);
  EXPECT_FALSE(has_flip_warning(r));
  const double edges[] = {0.0, 0.3, 0.55, 0.8, 1.05, 1.4};
  for (int b = 0; b + 1 < int(std::size(edges)); ++b) {
    double sum = 0, want = 0, vertex = 0;
    int n = 0;
    for (int f = 0; f < r.mesh.num_faces(); ++f) {
      if (!is_hexagon(r.face_type[f])) continue;
      const double d = centroid(r.mesh, f).norm();
      if (d < edges[b] || d >= edges[b + 1]) continue;
      sum += cell_diameter(r.mesh, f);
      vertex += diameter(r.mesh, f);
      want += D * attractor_factor(opt.guidance.attractors[0], centroid(r.mesh, f));
      ++n;
    }
    ASSERT_GE(n, 4) << "bin " << b;
    EXPECT_NEAR(sum / want, 1.0, 0.1) << "bin [" << edges[b] << ", " << edges[b + 1] << "): mean diameter "
                                       << sum / n << ", requested " << want / n << " over " << n << " hexagons";
    EXPECT_NEAR(vertex / want, 1.0, 0.25) << "bin " << b;
  }
  expect_hex_dominant(r);
  EXPECT_NEAR(r.guidance.min_multiplier, 0.5, 0.05);
  EXPECT_EQ(r.guidance.max_multiplier, 1.0);
}

// A size field that halves the size on the roof's x < 0 side: mean cell diameter ratio 2 ± 0.2
// away from the transition, no flipped triangles, seams exact (the param stage on its own too).
TEST(Guidance, SizeFieldHalvesOneSideOfTheRoof) {
  const TriMesh roof = generate_shape("roof", {.resolution = 64});
  std::vector<double> field(roof.num_vertices());
  const double D = 0.16;
  for (int v = 0; v < roof.num_vertices(); ++v) {
    const double x = roof.V[v].x();  // a smooth step from D/2 (x < −0.15) to D (x > 0.15)
    const double t = std::clamp((x + 0.15) / 0.3, 0.0, 1.0);
    field[v] = D * (0.5 + 0.5 * t * t * (3 - 2 * t));
  }
  PipelineOptions opt;
  opt.guidance.size_field = field;  // hex_size 0: the field's median sets the global size
  const PipelineResult r = run_pipeline(to_poly_mesh(roof), opt);
  EXPECT_FALSE(has_flip_warning(r));
  double small = 0, large = 0;
  int ns = 0, nl = 0;
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    if (!is_hexagon(r.face_type[f])) continue;
    const double x = centroid(r.mesh, f).x();
    const double d = cell_diameter(r.mesh, f);
    if (x < -0.35) small += d, ++ns;
    if (x > 0.35) large += d, ++nl;
  }
  ASSERT_GT(ns, 10);
  ASSERT_GT(nl, 5);
  EXPECT_NEAR((large / nl) / (small / ns), 2.0, 0.2) << ns << " small, " << nl << " large hexagons";
  expect_hex_dominant(r);

  // The param stage alone with the per-face factors: exactly seamless, nothing flipped.
  dupin::testing::StageInput in = dupin::testing::make_real_input(roof);
  ParamOptions popt;
  popt.hex_size = D / compute_normalization(roof.V).scale;  // the stages work with diagonal 1
  std::vector<double> vm(roof.num_vertices());
  for (int v = 0; v < roof.num_vertices(); ++v) vm[v] = field[v] / D;
  popt.face_size = face_multipliers(roof, vm);
  const FieldResult fr = dupin::testing::run_field(in);
  const ParamResult p = compute_seamless_param(in.mesh, in.topo, in.metric, in.shape, fr, popt);
  std::string first;
  EXPECT_EQ(dupin::testing::count_seam_violations(in.mesh, in.topo, p, &first), 0) << first;
  EXPECT_EQ(p.report.seam_residual, 0.0);
  EXPECT_EQ(p.report.flipped_triangles, 0);
}

// max_panel_diameter below the global size: the cells are planned smaller, and every face above
// the limit is one the statistics list (and flag), and only those.
TEST(Guidance, MaxPanelDiameterCapsTheCellsOrReportsThem) {
  const TriMesh roof = generate_shape("roof", {.resolution = 48});
  PipelineOptions opt;
  opt.hex_size = 0.3;
  opt.guidance.max_panel_diameter = 0.2;
  const PipelineResult r = run_pipeline(to_poly_mesh(roof), opt);
  std::set<int> above;
  for (int f = 0; f < r.mesh.num_faces(); ++f)
    if (diameter(r.mesh, f) > opt.guidance.max_panel_diameter) above.insert(f);
  const PanelSizes& ps = r.panel_sizes;
  EXPECT_EQ(ps.num_above, int(above.size()));
  EXPECT_EQ(std::set<int>(ps.above.begin(), ps.above.end()), above);
  ASSERT_EQ(ps.outside.size(), size_t(r.mesh.num_faces()));
  for (int f = 0; f < r.mesh.num_faces(); ++f) EXPECT_EQ(bool(ps.outside[f]), above.count(f) > 0) << f;
  EXPECT_LT(ps.median, opt.guidance.max_panel_diameter);
  EXPECT_LE(double(above.size()), 0.05 * r.mesh.num_faces());
  if (!above.empty()) {
    bool warned = false;
    for (const auto& w : r.warnings) warned |= w.find("above max_panel_diameter") != std::string::npos;
    EXPECT_TRUE(warned);
  }
  EXPECT_GT(r.guidance.limited_faces, 0);
}

// Multipliers of 1 everywhere change nothing: the guided path is the plain one bit for bit.
TEST(Guidance, UnitMultipliersChangeNothing) {
  const TriMesh roof = generate_shape("roof", {.resolution = 24});
  PipelineOptions opt;
  opt.hex_size = 0.25;
  const PipelineResult plain = run_pipeline(to_poly_mesh(roof), opt);
  opt.guidance.size_multiplier.assign(roof.num_vertices(), 1.0);
  const PipelineResult guided = run_pipeline(to_poly_mesh(roof), opt);
  EXPECT_EQ(plain.mesh.V, guided.mesh.V);
  EXPECT_EQ(plain.mesh.F, guided.mesh.F);
}

// The output cap counts the cells with the field: a field that would exceed it is floored (with a
// warning) when the global size fits, and the per-vertex arrays must match the input's vertices.
TEST(Guidance, OutputCapCountsTheFieldAndArraysMatchTheInput) {
  const TriMesh roof = generate_shape("roof", {.resolution = 24});
  PipelineOptions opt;
  opt.hex_size = 0.25;
  opt.compute_distance = false;
  const int plain = run_pipeline(to_poly_mesh(roof), opt).mesh.num_faces();
  opt.max_output_faces = int(1.5 * plain);
  opt.guidance.size_multiplier.assign(roof.num_vertices(), 0.25);  // 16 × the cells
  const PipelineResult r = run_pipeline(to_poly_mesh(roof), opt);
  EXPECT_GT(r.guidance.floor, 0.25);
  // the cap bounds the estimate (q-area over cell area); boundary cells come on top
  EXPECT_LE(r.mesh.num_faces(), 1.15 * opt.max_output_faces);
  EXPECT_GT(r.mesh.num_faces(), plain);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("max_output_faces") != std::string::npos;
  EXPECT_TRUE(warned);

  opt.guidance.size_multiplier.pop_back();
  try {
    run_pipeline(to_poly_mesh(roof), opt);
    FAIL() << "a short size_multiplier was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "params.size_multiplier");
  }
}

// Distances and falloffs of attractor_factor, and how several combine.
TEST(Guidance, AttractorFalloffAndCombination) {
  const Attractor line{.points = {Vec3(0, 0, 0), Vec3(1, 0, 0)}, .radius = 2, .falloff = Falloff::Linear, .factor = 0.5};
  EXPECT_DOUBLE_EQ(attractor_factor(line, Vec3(0.5, 1, 0)), 0.75);  // 1 from the segment
  EXPECT_DOUBLE_EQ(attractor_factor(line, Vec3(-1, 0, 0)), 0.75);   // 1 from its end
  EXPECT_DOUBLE_EQ(attractor_factor(line, Vec3(0.5, 3, 0)), 1.0);
  Attractor smooth = line;
  smooth.falloff = Falloff::Smooth;
  EXPECT_DOUBLE_EQ(attractor_factor(smooth, Vec3(0.5, 1, 0)), 0.75);  // smoothstep(½) = ½
  EXPECT_LT(attractor_factor(smooth, Vec3(0.5, 0.5, 0)), attractor_factor(line, Vec3(0.5, 0.5, 0)));

  TriMesh one;
  one.V = {Vec3(0.5, 1, 0), Vec3(0, 0, 0), Vec3(3, 3, 0)};
  one.F = {{0, 1, 2}};
  GuidanceOptions g;
  g.attractors = {line, line};
  g.size_multiplier = {2, 2, 2};
  const auto min = compute_size_multiplier(one, {0, 1, 2}, 1, g);
  EXPECT_DOUBLE_EQ(min.multiplier[0], 2 * 0.75);
  g.combine = AttractorCombine::Product;
  const auto product = compute_size_multiplier(one, {0, 1, 2}, 1, g);
  EXPECT_DOUBLE_EQ(product.multiplier[0], 2 * 0.75 * 0.75);
  g.size_multiplier = {1e-3, 1, 100};
  const auto clamped = compute_size_multiplier(one, {0, 1, 2}, 1, g);
  EXPECT_DOUBLE_EQ(clamped.min, g.min_multiplier);
  EXPECT_DOUBLE_EQ(clamped.max, g.max_multiplier);
  EXPECT_EQ(clamped.clamped, 2);
}
