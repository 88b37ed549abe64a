// Guide curves and a global orientation steer the rows of cells: inside a guide's band (and,
// with an orientation, wherever the curvature does not guide) the hexagons' edges run at 30°,
// 90° and 150° to the wanted direction, i.e. a row of cells follows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Largest mean edge-angle error (degrees, modulo 60°, against direction θ + 30°) over the
// hexagons whose centre lies within `band` of the line through the origin at θ (and 0.8 of it).
double worst_row_error(const PolyMesh& out, double theta_deg, double band) {
  const Vec3 d(std::cos(theta_deg * kDeg), std::sin(theta_deg * kDeg), 0);
  double worst = 0;
  int counted = 0;
  for (const auto& f : out.F) {
    if (f.size() != 6) continue;
    Vec3 c = Vec3::Zero();
    for (int v : f) c += out.V[v] / 6;
    if (c.head<2>().norm() > 0.8 || std::abs(d.x() * c.y() - d.y() * c.x()) > band) continue;
    double sum = 0;
    for (size_t i = 0; i < 6; ++i) {
      const Vec3 e = out.V[f[(i + 1) % 6]] - out.V[f[i]];
      const double a = std::fmod(std::atan2(e.y(), e.x()) / kDeg - theta_deg - 30 + 720, 60.0);
      sum += std::min(a, 60 - a);
    }
    worst = std::max(worst, sum / 6);
    ++counted;
  }
  EXPECT_GT(counted, 10);
  return worst;
}

TEST(PipelineGuides, RowsFollowAGuideCurveInsideItsBand) {
  const TriMesh in = make_disk(1, 24);
  const double theta = 45;
  PipelineOptions opt;
  opt.field.guide_curves = {{Vec3(-std::cos(theta * kDeg), -std::sin(theta * kDeg), 0),
                             Vec3(std::cos(theta * kDeg), std::sin(theta * kDeg), 0)}};
  opt.field.guide_radius = 0.3;
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_LE(worst_row_error(r.mesh, theta, 0.2), 2.0);
  // Unguided, the flat disk's rows take whatever direction the field's eigenvector has.
  EXPECT_GT(worst_row_error(run_pipeline(to_poly_mesh(in), {}).mesh, theta, 0.2), 2.0);
  EXPECT_EQ(r.flatness.faces_above, 0);
}

TEST(PipelineGuides, OrientationSetsTheRowsOfAFlatSurface) {
  const TriMesh in = make_disk(1, 24);
  PipelineOptions opt;
  opt.field.orientation = Vec3(1, 1, 0);
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_LE(worst_row_error(r.mesh, 45, 2.0), 2.0);
  opt.field.orientation = Vec3(1, 0, 0);
  EXPECT_LE(worst_row_error(run_pipeline(to_poly_mesh(in), opt).mesh, 0, 2.0), 2.0);
}

}  // namespace
