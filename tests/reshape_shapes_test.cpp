// Hex reshaping (paper §5.3, §6 "Reshaping", Fig. 3): measured shapes after moving
// vertices by the curvature vote, and the closed-form geometry of the three tilings.
#include <gtest/gtest.h>


#include "extract_test_util.h"
#include "reshape/reshape.h"

namespace dupin {
namespace {

using namespace testutil;

// Faces whose six vertices all moved along a matched edge: the ones whose shape is fully decided.
std::vector<int> fully_matched_hexes(const HexMesh& hm, const ReshapeResult& r) {
  std::vector<int> out;
  for (int f = 0; f < hm.mesh.num_faces(); ++f) {
    const auto& F = hm.mesh.F[f];
    if (F.size() != 6) continue;
    bool all = true;
    for (int v : F) all &= r.vertex_line[v] >= 0;
    if (all) out.push_back(f);
  }
  return out;
}

TEST(ReshapeShapes, CylinderParabolicGivesRectangularHexes) {
  const TriMesh m = make_cylinder(1.0, 2.0, 64, 20);
  const TriTopology t = build_topology(m);
  const ParamResult p = cylinder_param(m, t, 1.0, 10, Vec2(0.21, 0.13));
  const CurvatureResult cls = uniform_curvature(m, CurvatureClass::Parabolic);
  const HexMesh hm = extract_hex_mesh(m, t, cls, p);
  const MetricResult g = guide_metric(m, [](const Vec3& c) { return Vec3(-c[1], c[0], 0); });
  // Before reshaping the cells are convex hexagons.
  const ReshapeResult off = reshape_hexes(m, hm, cls, g, {.enabled = false});
  const ReshapeResult r = reshape_hexes(m, hm, cls, g);
  const auto faces = fully_matched_hexes(hm, r);
  ASSERT_GT(faces.size(), hm.mesh.num_faces() / 3);
  for (int f : faces) {
    EXPECT_EQ(off.face_shape[f], HexShape::Convex) << "face " << f;
    EXPECT_EQ(r.face_shape[f], HexShape::Rectangular) << "face " << f;
  }
  EXPECT_EQ(r.report.split_votes, 0);
  EXPECT_GE(r.report.rectangular, static_cast<int>(faces.size()));
  // The matched edge is the one around the axis (the guide), for every matched vertex.
  for (int v = 0; v < hm.mesh.num_vertices(); ++v) {
    const int j = r.vertex_line[v];
    if (j < 0) continue;
    const Vec3 d = hm.vertex_info[v].direction[j];
    const Vec3 x = hm.mesh.V[v];
    const Vec3 around = Vec3(-x[1], x[0], 0).normalized();
    EXPECT_GT(std::abs(d.dot(around)), 0.95);
  }
  // Reshaping keeps the connectivity and moves no boundary vertex.
  EXPECT_EQ(r.mesh.F, hm.mesh.F);
  for (int v = 0; v < hm.mesh.num_vertices(); ++v)
    if (hm.vertex_info[v].boundary) { EXPECT_EQ(r.mesh.V[v], hm.mesh.V[v]); }
}

TEST(ReshapeShapes, HyperbolicParaboloidHyperbolicGivesConcaveHexes) {
  const TriMesh m = make_hyperbolic_paraboloid(1.0, 40);
  const TriTopology t = build_topology(m);
  const ParamResult p = heightfield_param(m, t, 0.15, 0.2, Vec2(0.4, 0.1));
  const CurvatureResult cls = uniform_curvature(m, CurvatureClass::Hyperbolic);
  const HexMesh hm = extract_hex_mesh(m, t, cls, p);
  // G_u along the lifted "vertical" hex edge (the param is aligned, as the real one is): the
  // param's plane is rotated by 0.2, so that edge runs along (sin 0.2, cos 0.2) in (x, y).
  const MetricResult g = guide_metric(m, [](const Vec3& c) {
    const double s = std::sin(0.2), co = std::cos(0.2);
    return Vec3(s, co, c[1] * s + c[0] * co);  // lifted onto z = x·y
  });
  const ReshapeResult r = reshape_hexes(m, hm, cls, g);
  const auto faces = fully_matched_hexes(hm, r);
  ASSERT_GT(faces.size(), hm.mesh.num_faces() / 3);
  for (int f : faces) EXPECT_EQ(r.face_shape[f], HexShape::Concave) << "face " << f;
  // Elliptic classes leave the same faces convex.
  const CurvatureResult ell = uniform_curvature(m, CurvatureClass::Elliptic);
  const ReshapeResult re = reshape_hexes(m, hm, ell, g);
  for (int f : faces) EXPECT_EQ(re.face_shape[f], HexShape::Convex) << "face " << f;
}

// Closed forms (docs/method.md "Reshaping"): in the plane, with the matched edge as "vertical"
// axis y through the cell center, δ = ¼ puts the vertices on y = ±¾R and δ = ½ on y² − x² = R²/4.
TEST(ReshapeShapes, PlanarClosedForms) {
  const TriMesh m = make_square(30, 0.25, 11);
  const TriTopology t = build_topology(m);
  const double h = 0.15, R = h / std::sqrt(3.0);
  const ParamResult p = planar_param(m, t, h, 0.0, Vec2(0.17, 0.29));
  // Hex edges at 30°, 90°, 150° in the plane (angle 0): guide along y picks the vertical edges.
  const MetricResult g = guide_metric(m, [](const Vec3&) { return Vec3(0, 1, 0); });
  for (auto [cls, shape] : {std::pair{CurvatureClass::Parabolic, HexShape::Rectangular},
                            std::pair{CurvatureClass::Hyperbolic, HexShape::Concave},
                            std::pair{CurvatureClass::Elliptic, HexShape::Convex}}) {
    const CurvatureResult c = uniform_curvature(m, cls);
    const HexMesh hm = extract_hex_mesh(m, t, c, p);
    const ReshapeResult r = reshape_hexes(m, hm, c, g, {.smooth_blend = false});
    const auto faces = fully_matched_hexes(hm, r);
    ASSERT_GT(faces.size(), 50u);
    const double delta = cls == CurvatureClass::Parabolic ? 0.25 : cls == CurvatureClass::Hyperbolic ? 0.5 : 0;
    for (int f : faces) {
      EXPECT_EQ(r.face_shape[f], shape) << to_string(cls) << " face " << f;
      Vec3 center = Vec3::Zero();
      for (int v : hm.mesh.F[f]) center += hm.mesh.V[v] / 6.0;
      for (int v : hm.mesh.F[f]) {
        EXPECT_DOUBLE_EQ(r.vertex_delta[v], delta);
        const Vec3 d = r.mesh.V[v] - center;
        const double x = d[0], y = d[1];
        if (cls == CurvatureClass::Parabolic) { EXPECT_NEAR(std::abs(y), 0.75 * R, 1e-6); }
        if (cls == CurvatureClass::Hyperbolic) { EXPECT_NEAR(y * y - x * x, R * R / 4, 1e-6); }
        if (cls == CurvatureClass::Elliptic) { EXPECT_NEAR(d.norm(), R, 1e-6); }
      }
    }
  }
}

TEST(ReshapeShapes, VotesAndBlending) {
  const TriMesh m = make_square(30, 0.25, 5);
  const TriTopology t = build_topology(m);
  const ParamResult p = planar_param(m, t, 0.15, 0.0, Vec2(0.17, 0.29));
  const MetricResult g = guide_metric(m, [](const Vec3&) { return Vec3(0, 1, 0); });
  // Left half elliptic, right half hyperbolic.
  CurvatureResult c = uniform_curvature(m, CurvatureClass::Elliptic);
  for (int f = 0; f < m.num_faces(); ++f)
    if (m.V[m.F[f][0]][0] + m.V[m.F[f][1]][0] + m.V[m.F[f][2]][0] > 0) c.face_class[f] = CurvatureClass::Hyperbolic;
  const HexMesh hm = extract_hex_mesh(m, t, c, p);
  const ReshapeResult hard = reshape_hexes(m, hm, c, g, {.smooth_blend = false});
  const ReshapeResult soft = reshape_hexes(m, hm, c, g, {.smooth_blend = true, .blend_rings = 2});
  int intermediate = 0, far_ok = 0, far = 0;
  for (int v = 0; v < hm.mesh.num_vertices(); ++v) {
    if (hard.vertex_line[v] < 0) continue;
    const double dh = hard.vertex_delta[v], ds = soft.vertex_delta[v];
    EXPECT_TRUE(dh == 0 || dh == 0.25 || dh == 0.5) << dh;
    intermediate += ds > 0.01 && ds < 0.49 && ds != 0.25;
    const double x = hm.mesh.V[v][0];
    if (std::abs(x) > 0.5) {
      ++far;
      far_ok += ds == (x < 0 ? 0.0 : 0.5);
    }
  }
  EXPECT_GT(intermediate, 0);  // a gradual change across the class border (Fig. 11)
  EXPECT_EQ(far_ok, far);      // and the pure shapes away from it
  // Random classes make split votes; uniform ones none.
  CurvatureResult mixed = c;
  std::mt19937 rng(3);
  for (auto& k : mixed.face_class) k = static_cast<CurvatureClass>(1 + rng() % 3);
  EXPECT_GT(reshape_hexes(m, hm, mixed, g).report.split_votes, 0);
  EXPECT_EQ(reshape_hexes(m, hm, uniform_curvature(m, CurvatureClass::Parabolic), g).report.split_votes, 0);
}

TEST(ReshapeShapes, TenThousandTriangleTorusBecomesBricks) {
  // Extraction + reshaping time per mesh is measured by bench/ (dupin-bench), not here.
  const TriMesh m = make_torus(3.0, 1.0, 100, 50);  // 10,000 triangles
  const TriTopology t = build_topology(m);
  const ParamResult p = torus_param(m, t, 3.0, Vec2i(30, 0), Vec2i(-8, 16), Vec2(0.3, 0.6));
  const CurvatureResult c = uniform_curvature(m, CurvatureClass::Parabolic);
  // The lattice's "vertical" hex edges run along v2 = θ (around the tube): guide along θ.
  const MetricResult g = guide_metric(m, [](const Vec3& x) {
    const double rho = std::hypot(x[0], x[1]), th = std::atan2(x[2], rho - 3.0);
    return Vec3(-std::sin(th) * x[0] / rho, -std::sin(th) * x[1] / rho, std::cos(th));
  });
  const HexMesh hm = extract_hex_mesh(m, t, c, p);
  const ReshapeResult r = reshape_hexes(m, hm, c, g);
  EXPECT_EQ(hm.mesh.num_faces(), 30 * 16);
  EXPECT_GT(r.report.rectangular, 0.9 * hm.mesh.num_faces());
}

}  // namespace
}  // namespace dupin
