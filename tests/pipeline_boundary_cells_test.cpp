// Boundary-cell statistics of whole remeshes of flat shapes with boundaries (a disk, an annulus):
// the count is the faces with a boundary edge, every fraction is positive, the quantiles are in
// order, and the shapes are no more than the cells.
#include <gtest/gtest.h>

#include <set>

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
