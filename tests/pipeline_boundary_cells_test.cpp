// Boundary-cell statistics of whole remeshes of flat shapes with boundaries (a disk, an annulus):
// the count is the faces with a boundary edge, every fraction is positive, the quantiles are in
// order, and the shapes are no more than the cells; and a rim that bends within a cell keeps its
// corners on the output's boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "core/geometry.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

int faces_with_a_boundary_edge(const PolyMesh& m) {
  std::set<std::pair<int, int>> directed;
  for (const auto& f : m.F)
    for (size_t i = 0; i < f.size(); ++i) directed.insert({f[i], f[(i + 1) % f.size()]});
  int n = 0;
  for (const auto& f : m.F) {
    bool boundary = false;
    for (size_t i = 0; i < f.size(); ++i) boundary = boundary || !directed.count({f[(i + 1) % f.size()], f[i]});
    n += boundary;
  }
  return n;
}

}  // namespace

TEST(PipelineBoundaryCells, CountsAgreeOnADiskAndAnAnnulus) {
  for (const char* name : {"disk", "annulus"}) {
    SCOPED_TRACE(name);
    const TriMesh in = generate_shape(name, {.resolution = 32});
    PipelineOptions opt;
    opt.hex_size = 0.2;
    const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
    const BoundaryCellStats& b = r.statistics.boundary_cells;
    EXPECT_EQ(b.count, faces_with_a_boundary_edge(r.mesh));
    EXPECT_EQ(b.count, r.statistics.structure.count(FaceType::BoundaryCell));
    EXPECT_GT(b.count, 0);
    ASSERT_EQ(b.full_cell_source, FullCellSource::InteriorHexagons);
    EXPECT_GT(b.full_cell_area, 0);
    // A flat hexagon of diameter 0.2 has area 3√3/8 · 0.04 ≈ 0.026: the lattice is about that.
    EXPECT_NEAR(b.full_cell_area, 0.6495 * 0.04, 0.3 * 0.6495 * 0.04);
    EXPECT_GT(b.fraction_min, 0);
    EXPECT_LE(b.fraction_min, b.fraction_p10);
    EXPECT_LE(b.fraction_p10, b.fraction_median);
    EXPECT_LE(b.below_40_percent, b.count);
    EXPECT_GE(b.distinct_shapes, 1);
    EXPECT_LE(b.distinct_shapes, b.count);
    // The flatness tolerance, model units: relative by default, times the cells' median diameter.
    EXPECT_GT(b.shape_tolerance, 0);
    EXPECT_LT(b.shape_tolerance, 1e-3);
  }
}

namespace {
double area_2d(const PolyMesh& m, const std::vector<int>& f) {
  double a = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const Vec3 &p = m.V[f[i]], &q = m.V[f[(i + 1) % f.size()]];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return std::abs(a) / 2;
}
}  // namespace

TEST(PipelineBoundaryCells, AlignedPlateHasRowsOfAlikeCellsAlongItsSides) {
  // A flat 2 × 1 plate with align_boundary: a regular lattice, rows of equal cells along the long
  // sides, halves and whole cells in turn along the short ones, small pieces only at the corners.
  PipelineOptions opt;
  opt.field.align_boundary = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(make_plate(2, 1, 32)), opt);
  EXPECT_EQ(r.num_singularities, 0);
  EXPECT_LE(r.statistics.distance.max, 1e-9);
  std::set<std::pair<int, int>> directed;
  for (const auto& f : r.mesh.F)
    for (size_t i = 0; i < f.size(); ++i) directed.insert({f[i], f[(i + 1) % f.size()]});
  std::vector<double> hexagons;
  struct Cell {
    Vec3 centre;
    double area;
  };
  std::vector<Cell> cells;
  for (const auto& f : r.mesh.F) {
    bool boundary = false;
    Vec3 c = Vec3::Zero();
    for (size_t i = 0; i < f.size(); ++i) {
      boundary = boundary || !directed.count({f[(i + 1) % f.size()], f[i]});
      c += r.mesh.V[f[i]] / double(f.size());
    }
    if (boundary) cells.push_back({c, area_2d(r.mesh, f)});
    else if (f.size() == 6) hexagons.push_back(area_2d(r.mesh, f));
  }
  ASSERT_GT(hexagons.size(), 100u);
  std::nth_element(hexagons.begin(), hexagons.begin() + hexagons.size() / 2, hexagons.end());
  const double full = hexagons[hexagons.size() / 2], diameter = std::sqrt(full / 0.6495);
  std::vector<double> long_side, short_side;
  for (const Cell& cell : cells) {
    const double dx = 1 - std::abs(cell.centre.x()), dy = 0.5 - std::abs(cell.centre.y());
    if (dx < diameter && dy < diameter) continue;  // a corner
    (dy < dx ? long_side : short_side).push_back(cell.area / full);
  }
  ASSERT_GT(long_side.size(), 40u);
  ASSERT_GT(short_side.size(), 10u);
  for (double a : long_side) EXPECT_NEAR(a, 1.0, 0.1);
  for (double a : short_side) EXPECT_TRUE(std::abs(a - 0.5) < 0.1 || std::abs(a - 1.0) < 0.1) << a;
}

namespace {

// A flat regular polygon with `sides` corners (radius 1), each sector (centre, corner, next
// corner) split into n² triangles: its rim is straight between the corners.
TriMesh flat_polygon(int sides, int n) {
  TriMesh m;
  std::map<std::array<long, 2>, int> index;  // welds the sectors' shared points
  auto vertex = [&](const Vec3& p) {
    const std::array<long, 2> key{std::lround(p.x() * 1e9), std::lround(p.y() * 1e9)};
    auto [it, added] = index.emplace(key, int(m.V.size()));
    if (added) m.V.push_back(p);
    return it->second;
  };
  auto corner = [&](int k) {
    const double t = 2 * M_PI * k / sides;
    return Vec3(std::cos(t), std::sin(t), 0);
  };
  for (int s = 0; s < sides; ++s) {
    const Vec3 a = corner(s), b = corner(s + 1);
    auto at = [&](int i, int j) { return vertex((double(i) * a + double(j) * b) / n); };  // i + j ≤ n
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        m.F.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 2 <= n) m.F.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

}  // namespace

// A nonagon's corners turn by 40°; with the corner angle raised to 60° the corner rule lets them
// go, and a boundary cell whose stretch of the rim holds one cuts it off with its chord: all nine
// by 0.021–0.030 of the radius at 0.25 cells without the rim-bend rule. The rule keeps the
// farthest rim vertex of a stretch that its chord passes farther than 12 % of its length from;
// the corners it leaves lie near one end of a long chord.
TEST(PipelineBoundaryCells, ARimThatBendsWithinACellKeepsItsCorner) {
  const int sides = 9;
  const TriMesh in = flat_polygon(sides, 24);
  PipelineOptions opt;
  opt.hex_size = 0.25;
  opt.extract.boundary_corner_angle_deg = 60;
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  std::set<std::pair<int, int>> directed;
  for (const auto& f : r.mesh.F)
    for (size_t i = 0; i < f.size(); ++i) directed.insert({f[i], f[(i + 1) % f.size()]});
  int on_boundary = 0;
  double worst = 0;
  for (int k = 0; k < sides; ++k) {
    const Vec3 c(std::cos(2 * M_PI * k / sides), std::sin(2 * M_PI * k / sides), 0);
    double nearest = 1e30;
    for (auto [a, b] : directed)
      if (!directed.count({b, a})) nearest = std::min(nearest, (c - closest_on_segment(c, r.mesh.V[a], r.mesh.V[b])).norm());
    on_boundary += nearest < 1e-6;
    worst = std::max(worst, nearest);
  }
  EXPECT_GE(on_boundary, 2 * sides / 3);
  EXPECT_LT(worst, 0.025);
}
