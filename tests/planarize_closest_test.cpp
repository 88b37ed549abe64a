// Closest points on the boundary and feature polylines (planarize/closest.h): with a hint, a
// vertex stays on its own run of the polyline.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "generate/generators.h"
#include "planarize/closest.h"

namespace dupin::planarize_detail {
namespace {

TriMesh flat_square() {  // [-1, 1]² in z = 0, boundary a square
  TriMesh m = make_folded_plate(1.0, 8, 90);  // a grid with a row of vertices on x = 0
  for (auto& p : m.V) p.z() = 0;
  return m;
}

// Grid edges of flat_square() on the segment from a to b (axis-parallel, through grid lines).
std::vector<std::array<int, 2>> grid_edges_on(const TriMesh& m, const Vec3& a, const Vec3& b) {
  std::vector<std::array<int, 2>> out;
  auto on = [&](const Vec3& p) {
    const Vec3 d = b - a;
    const double t = (p - a).dot(d) / d.squaredNorm();
    return t >= -1e-12 && t <= 1 + 1e-12 && (a + t * d - p).norm() < 1e-12;
  };
  for (const auto& tri : m.F)
    for (int i = 0; i < 3; ++i) {
      const int u = tri[i], w = tri[(i + 1) % 3];
      if (u < w && on(m.V[u]) && on(m.V[w])) out.push_back({u, w});
    }
  return out;
}

TEST(SurfaceProjectorBoundary, AFeatureVertexDoesNotSlideRoundACorner) {
  // An L-shaped feature curve: down x = 0 to the centre, then along y = 0.
  const TriMesh m = flat_square();
  auto curve = grid_edges_on(m, Vec3(0, -1, 0), Vec3(0, 0, 0));
  const auto leg = grid_edges_on(m, Vec3(0, 0, 0), Vec3(1, 0, 0));
  curve.insert(curve.end(), leg.begin(), leg.end());
  ASSERT_EQ(curve.size(), 8u);
  const SurfaceProjector projector(m, curve);
  ClosestHint hint;
  EXPECT_NEAR((projector.closest_on_boundary(Vec3(0.02, -0.3, 0), hint) - Vec3(0, -0.3, 0)).norm(), 0, 1e-12);
  // Past the corner the other leg is closer (0.05 away), but the vertex came down the first: it
  // stops at the corner.
  const Vec3 p(0.2, 0.05, 0);
  EXPECT_NEAR((projector.closest_on_boundary(p, hint) - Vec3(0, 0, 0)).norm(), 0, 1e-12);
  // Without a hint the nearest leg wins.
  ClosestHint fresh;
  EXPECT_NEAR((projector.closest_on_boundary(p, fresh) - Vec3(0.2, 0, 0)).norm(), 0, 1e-12);
  // A boundary vertex slides round the square's corner as the faces need.
  ClosestHint rim;
  projector.closest_on_boundary(Vec3(0.9, -1.05, 0), rim);
  EXPECT_NEAR((projector.closest_on_boundary(Vec3(1.2, -0.9, 0), rim) - Vec3(1, -0.9, 0)).norm(), 0, 1e-12);
}

TEST(SurfaceProjectorBoundary, AVertexFollowsASmoothBoundaryAnyDistance) {
  const SurfaceProjector projector(make_disk(1.0, 16));
  ClosestHint hint;
  const Vec3 start = projector.closest_on_boundary(Vec3(1.1, 0, 0), hint);
  EXPECT_NEAR(start.norm(), 1.0, 1e-9);
  // A quarter turn away, over many short segments that turn a little each: the walk follows.
  const double a = 0.5 * std::numbers::pi;
  const Vec3 q = projector.closest_on_boundary(Vec3(1.1 * std::cos(a), 1.1 * std::sin(a), 0), hint);
  EXPECT_NEAR(q.x(), 0, 0.02);
  EXPECT_NEAR(q.y(), 1, 0.02);
}

TEST(SurfaceProjectorBoundary, AFeatureVertexStaysOnItsCrease) {
  // A fold across the square (x = 0) meets the boundary at (0, ±1): a vertex on the fold near the
  // boundary stays on the fold, though the boundary is closer.
  TriMesh m = flat_square();
  std::vector<std::array<int, 2>> fold;
  for (const auto& t : m.F)
    for (int i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      if (a < b && m.V[a].x() == 0 && m.V[b].x() == 0) fold.push_back({a, b});
    }
  ASSERT_EQ(fold.size(), 8u);
  const SurfaceProjector projector(m, fold);
  ClosestHint hint;
  EXPECT_NEAR((projector.closest_on_boundary(Vec3(0.01, -0.5, 0), hint) - Vec3(0, -0.5, 0)).norm(), 0, 1e-12);
  const Vec3 q = projector.closest_on_boundary(Vec3(0.05, -0.98, 0), hint);
  EXPECT_NEAR((q - Vec3(0, -0.98, 0)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace dupin::planarize_detail
