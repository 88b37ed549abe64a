// The fabrication stage through the driver: off by default (no output changes), and on a remeshed
// unit cube the flat outlines' areas add up to the output mesh's area, every face is a panel on a
// sheet, and every edge a beam.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pipeline.h"

using namespace dupin;

namespace {

// Unit cube [0, 1]³, each side an n × n grid of squares split into two triangles, outward.
PolyMesh unit_cube(int n) {
  TriMesh m;
  auto corner = [](int axis, int sign, double u, double v) {
    Vec3 p;
    p[axis] = sign > 0 ? 1.0 : 0.0;
    p[(axis + 1) % 3] = u;
    p[(axis + 2) % 3] = v;
    return p;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int b = m.num_vertices();
          for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}})
            m.V.push_back(corner(axis, sign, double(i + di) / n, double(j + dj) / n));
          // (axis+1) × (axis+2) = axis: counter-clockwise seen from outside on the + side
          if (sign > 0) {
            m.F.push_back({b, b + 1, b + 2});
            m.F.push_back({b, b + 2, b + 3});
          } else {
            m.F.push_back({b, b + 2, b + 1});
            m.F.push_back({b, b + 3, b + 2});
          }
        }
  return to_poly_mesh(m);  // the pipeline welds the repeated corners
}

// Area of each polygon fanned from its vertex centroid, in 3D: independent of the panels' frames.
double mesh_area(const PolyMesh& m) {
  double a = 0;
  for (const auto& f : m.F) {
    Vec3 c = Vec3::Zero();
    for (int v : f) c += m.V[v] / double(f.size());
    Vec3 n = Vec3::Zero();
    for (size_t i = 0; i < f.size(); ++i) n += (m.V[f[i]] - c).cross(m.V[f[(i + 1) % f.size()]] - c);
    a += 0.5 * n.norm();
  }
  return a;
}

TEST(PipelineFabrication, OffByDefault) {
  PipelineOptions opt;
  opt.hex_size = 0.3;
  const PipelineResult r = run_pipeline(unit_cube(6), opt);
  EXPECT_TRUE(r.fabrication.panels.empty());
  EXPECT_TRUE(r.fabrication.sheets.parts.empty());
  for (const auto& t : r.times) EXPECT_NE(t.stage, "fabricate");
}

TEST(PipelineFabrication, UnitCubeOutlinesAddUpToTheMeshArea) {
  PipelineOptions opt;
  opt.hex_size = 0.3;
  opt.fabrication = true;
  opt.planarize.exact_planes = true;
  const PipelineResult r = run_pipeline(unit_cube(6), opt);
  const FabricationResult& fab = r.fabrication;
  ASSERT_GT(r.mesh.num_faces(), 10);
  ASSERT_EQ(int(fab.panels.size()), r.mesh.num_faces());
  EXPECT_EQ(int(fab.nodes.size()), r.mesh.num_vertices());
  EXPECT_EQ(fab.sheets.parts.size(), fab.panels.size());
  double outlines = 0;
  for (const Panel& p : fab.panels) {
    EXPECT_GT(p.area, 0) << "panel " << p.id;
    outlines += p.area;
  }
  EXPECT_NEAR(outlines, mesh_area(r.mesh), 1e-9);
  // closed surface: every beam between two panels; χ = 2
  for (const Beam& b : fab.beams) EXPECT_GE(b.faces[1], 0);
  EXPECT_EQ(r.mesh.num_vertices() - int(fab.beams.size()) + r.mesh.num_faces(), 2);
  EXPECT_GE(fab.statistics.panel_types, 1);
  EXPECT_LE(fab.statistics.panel_types, r.mesh.num_faces());
  bool timed = false;
  for (const auto& t : r.times) timed = timed || t.stage == "fabricate";
  EXPECT_TRUE(timed);
}

TEST(PipelineFabrication, OptionsAreValidatedAsRequestParameters) {
  PipelineOptions opt;
  opt.fabricate.congruence_tolerance = -1;
  try {
    validate_options(opt);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "params.congruence_tolerance");
  }
}

}  // namespace
