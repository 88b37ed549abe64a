// Guide curves and a global orientation steer the rows of cells: inside a guide's band (and,
// with an orientation, wherever the curvature does not guide) the hexagons' edges run at 30°,
// 90° and 150° to the wanted direction, i.e. a row of cells follows it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "generate/generators.h"
#include "pipeline.h"
#include "rows_test_util.h"

using namespace dupin;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Largest mean edge-angle error (degrees, modulo 60°, against direction θ + 30°) over the
// hexagons whose centre lies within `band` of the line through the origin at θ (and 0.8 of it).
double worst_row_error(const PolyMesh& out, double theta_deg, double band) {
  const Vec3 d(std::cos(theta_deg * kDeg), std::sin(theta_deg * kDeg), 0);
  const auto r = dupin::testing::row_error(out, Vec3::UnitZ(), d, [&](const std::vector<int>&, const Vec3& c) {
    return c.head<2>().norm() <= 0.8 && std::abs(d.x() * c.y() - d.y() * c.x()) <= band;
  });
  EXPECT_GT(r.counted, 10);
  return r.worst;
}

// A straight guide through the origin at θ (band 0.3) on the flat `in`: the rows inside the band
// follow it; unguided, the rows take whatever direction the field's eigenvector has.
void expect_rows_follow_guide(const TriMesh& in, double theta) {
  PipelineOptions opt;
  opt.field.guide_curves = {{Vec3(-std::cos(theta * kDeg), -std::sin(theta * kDeg), 0),
                             Vec3(std::cos(theta * kDeg), std::sin(theta * kDeg), 0)}};
  opt.field.guide_radius = 0.3;
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_LE(worst_row_error(r.mesh, theta, 0.2), 2.0);
  EXPECT_GT(worst_row_error(run_pipeline(to_poly_mesh(in), {}).mesh, theta, 0.2), 2.0);
  EXPECT_EQ(r.flatness.faces_above, 0);
}

TEST(PipelineGuides, RowsFollowAGuideCurveInsideItsBand) { expect_rows_follow_guide(make_disk(1, 24), 45); }

// The same at 30° on a rectangular plate.
TEST(PipelineGuides, RowsFollowAThirtyDegreeGuideOnAPlate) { expect_rows_follow_guide(make_plate(2.4, 1.6, 30), 30); }

TEST(PipelineGuides, OrientationSetsTheRowsOfAFlatSurface) {
  const TriMesh in = make_disk(1, 24);
  PipelineOptions opt;
  opt.field.orientation = Vec3(1, 1, 0);
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_LE(worst_row_error(r.mesh, 45, 2.0), 2.0);
  opt.field.orientation = Vec3(1, 0, 0);
  EXPECT_LE(worst_row_error(run_pipeline(to_poly_mesh(in), opt).mesh, 0, 2.0), 2.0);
}

// The flat top cap of a closed cylinder (a 90° crease at its rim): the hexagons inside it are cut
// along the orientation's projection into the cap's plane (z · [1, 0, 0] = 0: the x axis itself);
// unoriented, the cap takes whatever rows the side's field hands it across the rim. The metric is
// near-isotropic (a = 0.1): at the default a = 5 the side's anisotropy is interpolated into the
// flat cap and holds its rows about 10° off the orientation.
TEST(PipelineGuides, OrientationSetsTheRowsOnACylindersFlatCap) {
  const TriMesh in = generate_shape("capped_cylinder", {.resolution = 64});
  const double top = 1.0;  // half the default height: the cap's plane
  // Hexagons whose every vertex is on the cap, centred within 0.6 of its radius (about three
  // cells or more from the rim).
  auto cap_rows = [&](const PipelineResult& r) {
    auto inside = [&](const std::vector<int>& f, const Vec3& c) {
      bool on_cap = c.head<2>().norm() <= 0.6;
      for (int v : f) on_cap = on_cap && std::abs(r.mesh.V[v].z() - top) < 1e-4;
      return on_cap;
    };
    return dupin::testing::row_error(r.mesh, Vec3::UnitZ(), Vec3(1, 0, 0), inside);
  };
  PipelineOptions opt;
  opt.metric.a = 0.1;
  const auto plain = cap_rows(run_pipeline(to_poly_mesh(in), opt));
  opt.field.orientation = Vec3(1, 0, 0);
  const auto oriented = cap_rows(run_pipeline(to_poly_mesh(in), opt));
  EXPECT_GT(oriented.counted, 50);
  EXPECT_LE(oriented.worst, 2.0) << oriented.counted << " cap hexagons";
  EXPECT_GT(plain.counted, 50);
  EXPECT_GT(plain.worst, 2.0) << plain.counted << " cap hexagons";
}

}  // namespace
