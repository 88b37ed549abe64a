// The fabrication stage on meshes with known answers: a flat regular hexagon grid in a tilted
// plane (one panel type, one beam length, 120° nodes, 180° dihedrals), a cylinder of rectangular
// panels (one type per ring, 180° − 360°/n across the vertical beams), and clustering that merges
// a rotated and a mirrored copy of an irregular panel but not a perturbed one.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "fabricate/fabricate.h"
#include "fabricate_test_util.h"

using namespace dupin;

namespace {

const double kPi = std::numbers::pi;

Eigen::Matrix3d tilt() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitZ())).toRotationMatrix();
}

TEST(FabricateHexGrid, PanelsAreRegularHexagonsInTheirOwnFrame) {
  const double s = 0.4;
  const Eigen::Matrix3d R = tilt();
  const PolyMesh m = test::hexagon_grid(s, 2, R, Vec3(10, -3, 7));
  ASSERT_EQ(m.num_faces(), 19);
  const FabricationResult r = fabricate(m);
  ASSERT_EQ(r.panels.size(), 19u);
  const Vec3 n = R * Vec3::UnitZ();
  for (const Panel& p : r.panels) {
    ASSERT_EQ(p.outline.size(), 6u);
    EXPECT_NEAR(p.area, 1.5 * std::sqrt(3.0) * s * s, 1e-12);
    EXPECT_NEAR(p.perimeter, 6 * s, 1e-12);
    EXPECT_NEAR(p.diameter, 2 * s, 1e-12);
    EXPECT_NEAR(p.max_plane_distance, 0, 1e-12);
    EXPECT_NEAR(p.planarity, 0, 1e-9);
    EXPECT_NEAR(p.normal.dot(n), 1, 1e-12);
    // the plane holds the face's corners, the frame is orthonormal with x along a side
    for (int v : p.vertices) EXPECT_NEAR(p.normal.dot(m.V[v]), p.offset, 1e-12);
    EXPECT_NEAR(p.x_axis.dot(p.y_axis), 0, 1e-12);
    EXPECT_NEAR(p.x_axis.cross(p.y_axis).dot(p.normal), 1, 1e-12);
    Vec2 c = Vec2::Zero();
    for (const Vec2& q : p.outline) c += q / 6.0;
    EXPECT_NEAR(c.norm(), 0, 1e-12);  // origin at the centroid
    bool side_along_x = false;
    for (size_t i = 0; i < 6; ++i) {
      const Vec2 d = p.outline[(i + 1) % 6] - p.outline[i];
      side_along_x = side_along_x || (std::abs(d.y()) < 1e-12 && std::abs(d.x() - s) < 1e-12);
    }
    EXPECT_TRUE(side_along_x);
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(p.inner_angles[i], 120, 1e-9);
      EXPECT_NEAR(p.outer_angles[i], 240, 1e-9);
      // the outline is the corners in the frame
      const Vec3 back = p.origin + p.outline[i].x() * p.x_axis + p.outline[i].y() * p.y_axis;
      EXPECT_NEAR((back - m.V[p.vertices[i]]).norm(), 0, 1e-12);
    }
  }
  EXPECT_EQ(r.statistics.panel_types, 1);
  ASSERT_EQ(r.types.size(), 1u);
  EXPECT_EQ(r.types[0].panels.size(), 19u);
}

TEST(FabricateHexGrid, NodesAndBeams) {
  const double s = 0.4;
  const PolyMesh m = test::hexagon_grid(s, 2, tilt(), Vec3(10, -3, 7));
  const FabricationResult r = fabricate(m);
  // V − E + F = 1 for a disk
  EXPECT_EQ(int(r.nodes.size()) - int(r.beams.size()) + 19, 1);
  EXPECT_NEAR(r.statistics.edge_length_min, s, 1e-12);
  EXPECT_NEAR(r.statistics.edge_length_median, s, 1e-12);
  EXPECT_NEAR(r.statistics.edge_length_max, s, 1e-12);
  EXPECT_EQ(r.statistics.distinct_lengths, 1);
  int interior = 0, boundary_beams = 0;
  for (const Node& v : r.nodes) {
    EXPECT_NEAR(v.normal.dot(tilt() * Vec3::UnitZ()), 1, 1e-12);
    if (v.boundary) continue;
    ++interior;
    ASSERT_EQ(v.valence, 3);
    ASSERT_EQ(v.angles.size(), 3u);
    for (double a : v.angles) EXPECT_NEAR(a, 120, 1e-9);
  }
  EXPECT_EQ(interior, 24);  // 6 (rings = 1 grid's boundary) + 18 next ring in
  for (const Beam& b : r.beams) {
    EXPECT_NEAR(b.length, s, 1e-12);
    EXPECT_NEAR(b.node_axis_deviation, 0, 1e-9);
    if (b.faces[1] < 0) {
      ++boundary_beams;
      EXPECT_TRUE(std::isnan(b.dihedral_angle));
    } else {
      EXPECT_NEAR(b.dihedral_angle, 180, 1e-9);
    }
  }
  EXPECT_EQ(boundary_beams, 30);
}

TEST(FabricateCylinder, TypesPerRingAndDihedrals) {
  const int n = 12;
  const PolyMesh m = test::cylinder_rings(2.0, n, {0.0, 1.0, 2.5, 4.5});
  const FabricationResult r = fabricate(m);
  const double chord = 2 * 2.0 * std::sin(kPi / n);
  ASSERT_EQ(r.types.size(), 3u);  // one per ring height
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r.types[k].panels.size(), size_t(n));
    for (int f : r.types[k].panels) EXPECT_EQ(f / n, k);
  }
  const double heights[] = {1.0, 1.5, 2.0};
  for (const Panel& p : r.panels) {
    EXPECT_NEAR(p.area, chord * heights[p.id / n], 1e-12);
    for (double a : p.inner_angles) EXPECT_NEAR(a, 90, 1e-9);
    EXPECT_NEAR(p.normal.z(), 0, 1e-12);
  }
  for (const Beam& b : r.beams) {
    EXPECT_NEAR(b.node_axis_deviation, 0, 1e-9);  // radial node axes: torsion-free
    const bool vertical = std::abs(m.V[b.vertices[0]].z() - m.V[b.vertices[1]].z()) > 0.5;
    if (b.faces[1] < 0) {
      EXPECT_FALSE(vertical);
      continue;
    }
    // convex fold about the vertical beams, none across the rings
    EXPECT_NEAR(b.dihedral_angle, vertical ? 180.0 - 360.0 / n : 180.0, 1e-9) << b.id;
  }
  EXPECT_EQ(r.statistics.distinct_lengths, 4);  // the chord and three heights
  EXPECT_NEAR(r.statistics.edge_length_min, 1.0, 1e-12);  // the chord is 1.035
  EXPECT_NEAR(r.statistics.edge_length_max, 2.0, 1e-12);
  for (const Node& v : r.nodes) {
    if (v.boundary) continue;
    ASSERT_EQ(v.valence, 4);
    for (double a : v.angles) EXPECT_NEAR(a, 90, 1e-9);
  }
}

TEST(FabricateCylinder, ConcaveFoldSeenFromInside) {
  // the same cylinder with the faces reversed (normals inward) folds towards its normals
  PolyMesh m = test::cylinder_rings(2.0, 8, {0.0, 1.0});
  for (auto& f : m.F) std::reverse(f.begin(), f.end());
  for (const Beam& b : fabricate(m).beams)
    if (b.faces[1] >= 0) {
      EXPECT_NEAR(b.dihedral_angle, 180.0 + 45.0, 1e-9);
    }
}

// An irregular pentagon in 3D, its copy rotated in space, its mirror image, and a copy with one
// corner moved by 10 × the tolerance.
PolyMesh pentagon_family(double moved) {
  const std::vector<Vec2> p = {{0, 0}, {1.3, 0.1}, {1.6, 0.9}, {0.7, 1.5}, {-0.2, 0.8}};
  PolyMesh m;
  auto add = [&](const Eigen::Matrix3d& R, const Vec3& t, bool mirror, double dx) {
    std::vector<int> f;
    for (size_t i = 0; i < p.size(); ++i) {
      Vec3 q(p[i].x() + (i == 2 ? dx : 0.0), p[i].y(), 0);
      if (mirror) q.x() = -q.x();
      f.push_back(m.num_vertices());
      m.V.push_back(R * q + t);
    }
    if (mirror) std::reverse(f.begin(), f.end());  // keeps the face's normal on the same side
    m.F.push_back(f);
  };
  add(Eigen::Matrix3d::Identity(), Vec3::Zero(), false, 0);
  add(tilt(), Vec3(5, 1, 2), false, 0);
  add(Eigen::AngleAxisd(2.0, Vec3::UnitY()).toRotationMatrix(), Vec3(-4, 0, 1), true, 0);
  add(tilt(), Vec3(0, 6, 0), false, moved);
  return m;
}

TEST(FabricateClusters, RotatedAndMirroredCopiesAreOneType) {
  const double tol = 1e-4;
  const PolyMesh m = pentagon_family(10 * tol);
  std::vector<Panel> panels = compute_panels(m);
  const std::vector<PanelType> types = cluster_panels(panels, tol);
  ASSERT_EQ(types.size(), 2u);
  EXPECT_EQ(types[0].panels, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(types[1].panels, (std::vector<int>{3}));
  EXPECT_EQ(panels[2].type, 0);
  EXPECT_EQ(panels[3].type, 1);
  // the perturbed one joins at a tolerance above its offset; a mirror image is not a rotation
  EXPECT_TRUE(congruent(panels[0].outline, panels[3].outline, 20 * tol));
  std::vector<Vec2> mirrored_only;
  for (auto q : panels[0].outline) mirrored_only.emplace_back(-q.x(), q.y());
  std::reverse(mirrored_only.begin(), mirrored_only.end());
  EXPECT_TRUE(congruent(panels[0].outline, mirrored_only, 1e-12));
  EXPECT_FALSE(congruent(panels[0].outline, std::vector<Vec2>(panels[0].outline.begin(), panels[0].outline.end() - 1), 1));
}

TEST(FabricatePanels, FrameOriginIsTheAreaCentroid) {
  // an irregular pentagon: its area centroid is not its corner mean
  const PolyMesh m = pentagon_family(0);
  for (const Panel& p : compute_panels(m)) {
    double a = 0;
    Vec2 c = Vec2::Zero();
    for (size_t i = 0; i < p.outline.size(); ++i) {
      const Vec2 &q = p.outline[i], &r = p.outline[(i + 1) % p.outline.size()];
      const double w = q.x() * r.y() - q.y() * r.x();
      a += w / 2;
      c += w * (q + r) / 6;
    }
    EXPECT_NEAR(a, p.area, 1e-12);
    EXPECT_NEAR(c.norm() / a, 0, 1e-12) << "panel " << p.id;
    for (size_t i = 0; i < p.outline.size(); ++i)
      EXPECT_NEAR((p.origin + p.outline[i].x() * p.x_axis + p.outline[i].y() * p.y_axis - m.V[p.vertices[i]]).norm(), 0, 1e-12);
  }
}

TEST(FabricateClusters, ToleranceFromTheOptions) {
  const PolyMesh m = pentagon_family(1e-3);
  EXPECT_EQ(fabricate(m, {.congruence_tolerance = 1e-4}).statistics.panel_types, 2);
  EXPECT_EQ(fabricate(m, {.congruence_tolerance = 1e-2}).statistics.panel_types, 1);
  // automatic: 1e-3 × the mean edge length (about 1): the 1e-3 move is above it
  const FabricationResult r = fabricate(m);
  EXPECT_NEAR(r.statistics.congruence_tolerance, 1e-3 * mean_edge_length(m), 1e-15);
}

TEST(FabricateLengths, DistinctWithinTolerance) {
  EXPECT_EQ(count_distinct({1.0, 1.0005, 1.002, 2.0, 2.0009}, 1e-3), 3);
  EXPECT_EQ(count_distinct({}, 1e-3), 0);
  EXPECT_EQ(count_distinct({3, 1, 2}, 0), 3);
}

TEST(FabricateOptions, RangesAreChecked) {
  const PolyMesh m = test::cylinder_rings(1.0, 6, {0.0, 1.0});
  EXPECT_THROW(fabricate(m, {.congruence_tolerance = -1}), InvalidInput);
  EXPECT_THROW(fabricate(m, {.joint_width = std::nan("")}), InvalidInput);
  try {
    fabricate(m, {.sheet_width = -2});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "fabricate.sheet_width");
  }
}

TEST(FabricateTopology, EdgeOfThreeFacesIsRefused) {
  PolyMesh m;
  m.V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_THROW(fabricate(m), TopologyError);
}

}  // namespace
