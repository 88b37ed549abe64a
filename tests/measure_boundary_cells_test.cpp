// Boundary-cell statistics on hand-built meshes with known answers: the shape count (congruence
// with rotations and mirror images, within the tolerance) and the area fractions of a full cell.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "measure/measure.h"

using namespace dupin;

namespace {

// Appends a separate face (its own vertices: every edge is a boundary edge) with corners `q` in
// the plane z = 0, rotated by `angle` and moved by `offset`.
void add_face(PolyMesh& m, const std::vector<Vec2>& q, double angle = 0, Vec2 offset = Vec2::Zero()) {
  std::vector<int> f;
  const double c = std::cos(angle), s = std::sin(angle);
  for (const auto& p : q) {
    f.push_back(m.num_vertices());
    m.V.emplace_back(c * p.x() - s * p.y() + offset.x(), s * p.x() + c * p.y() + offset.y(), 0.0);
  }
  m.F.push_back(f);
}

// The mirror image (x → −x), reversed so it stays counter-clockwise.
std::vector<Vec2> mirrored(const std::vector<Vec2>& q) {
  std::vector<Vec2> out(q.rbegin(), q.rend());
  for (auto& p : out) p.x() = -p.x();
  return out;
}

// Hexagons of circumradius 1 on `rings` rings around one (1, 7, 19, ...), vertices shared.
PolyMesh hex_patch(int rings) {
  PolyMesh m;
  std::map<std::pair<long long, long long>, int> id;
  const double pi = std::numbers::pi;
  for (int a = -rings; a <= rings; ++a)
    for (int b = -rings; b <= rings; ++b) {
      if (std::abs(a + b) > rings) continue;
      const Vec2 c(1.5 * a, std::sqrt(3.0) * (b + 0.5 * a));
      std::vector<int> f;
      for (int k = 0; k < 6; ++k) {
        const Vec2 p = c + Vec2(std::cos(pi / 3 * k), std::sin(pi / 3 * k));
        const auto key = std::make_pair(std::llround(p.x() * 1e6), std::llround(p.y() * 1e6));
        auto [it, fresh] = id.emplace(key, m.num_vertices());
        if (fresh) m.V.emplace_back(p.x(), p.y(), 0.0);
        f.push_back(it->second);
      }
      m.F.push_back(f);
    }
  return m;
}

}  // namespace

TEST(MeasureBoundaryCells, CongruentShapesCountedOnceMirrorImagesIncluded) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec2> rectangle{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const std::vector<Vec2> chiral{{0, 0}, {2, 0}, {2, 1}, {0.5, 1.5}};  // no mirror symmetry
  PolyMesh m;
  add_face(m, square);
  add_face(m, square, 0.5, {5, 5});         // rotated and moved: the same shape
  add_face(m, rectangle, 0, {10, 0});       // another shape
  add_face(m, chiral, 0, {0, 10});          // a third
  add_face(m, mirrored(chiral), 1.0, {10, 10});  // its mirror image: the same shape
  std::vector<Vec2> close = chiral, far = chiral;
  close[3].x() += 1e-4;  // within the tolerance
  far[3].x() += 1e-2;    // beyond it: a fourth shape
  add_face(m, close, 2.0, {20, 0});
  add_face(m, far, 0, {20, 10});
  const auto types = classify_faces(m);
  const BoundaryCellStats s = measure_boundary_cells(m, types, {.tolerance = 1e-3});
  EXPECT_EQ(s.count, 7);
  EXPECT_EQ(s.distinct_shapes, 4);
  EXPECT_EQ(s.shape_tolerance, 1e-3);
  // A tolerance that takes the far corner in merges it; one too small to take the close one splits it.
  EXPECT_EQ(measure_boundary_cells(m, types, {.tolerance = 0.1}).distinct_shapes, 3);
  EXPECT_EQ(measure_boundary_cells(m, types, {.tolerance = 1e-5}).distinct_shapes, 5);
  // No interior hexagon and no nominal cell: no fractions.
  EXPECT_EQ(s.full_cell_source, FullCellSource::None);
  EXPECT_EQ(s.fraction_median, 0);
  // With a nominal cell of area 2: the square is half of it, the rectangle a whole one.
  const BoundaryCellStats n = measure_boundary_cells(m, types, {.tolerance = 1e-3, .nominal_cell_area = 2});
  EXPECT_EQ(n.full_cell_source, FullCellSource::Nominal);
  EXPECT_NEAR(n.fraction_min, 0.5, 1e-12);
  EXPECT_EQ(n.below_40_percent, 0);
}

TEST(MeasureBoundaryCells, FullCellIsTheMedianInteriorHexagon) {
  // Two rings: 7 interior hexagons, 12 on the boundary, all regular and alike.
  PolyMesh m = hex_patch(2);
  const auto types = classify_faces(m);
  BoundaryCellStats s = measure_boundary_cells(m, types, {.tolerance = 1e-6});
  EXPECT_EQ(s.count, 12);
  EXPECT_EQ(s.full_cell_source, FullCellSource::InteriorHexagons);
  EXPECT_NEAR(s.full_cell_area, 3 * std::sqrt(3.0) / 2, 1e-9);
  EXPECT_NEAR(s.fraction_min, 1, 1e-9);
  EXPECT_NEAR(s.fraction_median, 1, 1e-9);
  EXPECT_EQ(s.distinct_shapes, 1);
  // A small separate trapezoid: a second shape, below 40 % of a full cell (0.375 / 2.598).
  add_face(m, {{0, 0}, {1, 0}, {0.75, 0.5}, {0.25, 0.5}}, 0, {20, 0});
  s = measure_boundary_cells(m, classify_faces(m), {.tolerance = 1e-6});
  EXPECT_EQ(s.count, 13);
  EXPECT_EQ(s.distinct_shapes, 2);
  EXPECT_EQ(s.below_40_percent, 1);
  EXPECT_NEAR(s.fraction_min, 0.375 / (3 * std::sqrt(3.0) / 2), 1e-9);
  EXPECT_NEAR(s.fraction_p10, 1, 1e-9);  // nearest rank of 13: the second smallest
  EXPECT_NEAR(s.fraction_median, 1, 1e-9);
}
