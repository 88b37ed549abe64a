// Rows of cells along a feature curve (align_features): the field runs along the crease, the
// parametrization puts the crease between two rows, and extraction moves the cells' tips onto it,
// so the cells beside the crease are hexagonal bricks and every node along it has degree 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "features/features.h"
#include "generate/generators.h"
#include "pipeline.h"

using namespace dupin;

namespace {

struct Counts {
  int interior_degree3 = 0, interior_other = 0;
  int crease_faces = 0, crease_hexagons = 0;
};

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Degrees of the interior output vertices, and the faces with an edge on a crease of the input
// (both ends on it).
Counts count(const TriMesh& in, const PolyMesh& out, double eps) {
  const TriTopology t = build_topology(in);
  const auto creases = detect_feature_curves(in, t).edge_list(in, t);
  std::map<std::pair<int, int>, int> edge_faces;
  for (const auto& f : out.F)
    for (size_t i = 0; i < f.size(); ++i) {
      const int a = f[i], b = f[(i + 1) % f.size()];
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<int> degree(out.num_vertices(), 0);
  std::vector<uint8_t> boundary(out.num_vertices(), 0);
  for (const auto& [e, n] : edge_faces) {
    ++degree[e.first], ++degree[e.second];
    if (n == 1) boundary[e.first] = boundary[e.second] = 1;
  }
  Counts c;
  for (int v = 0; v < out.num_vertices(); ++v)
    if (!boundary[v]) (degree[v] == 3 ? c.interior_degree3 : c.interior_other)++;
  auto on_valley = [&](const Vec3& p) {
    for (auto [a, b] : creases)
      if (segment_distance(p, in.V[a], in.V[b]) < eps) return true;
    return false;
  };
  for (const auto& f : out.F) {
    bool crease = false;
    for (size_t i = 0; i < f.size(); ++i)
      crease = crease || (on_valley(out.V[f[i]]) && on_valley(out.V[f[(i + 1) % f.size()]]));
    if (!crease) continue;
    ++c.crease_faces;
    c.crease_hexagons += f.size() == 6;
  }
  return c;
}

TEST(PipelineBricks, LRoofCreasesAreLinedWithBricks) {
  const TriMesh in = make_l_roof(1, 24);
  PipelineOptions opt;
  opt.field.align_features = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  const Counts c = count(in, r.mesh, 1e-6 * bbox_diagonal(in.V));
  ASSERT_GT(c.crease_faces, 20);
  // Without the rows (cells cut at random heights) about 3 % of the nodes have degree 4 and a
  // third of the cells on the valley are pentagons or heptagons.
  EXPECT_GE(double(c.interior_degree3) / (c.interior_degree3 + c.interior_other), 0.99);
  EXPECT_GE(double(c.crease_hexagons) / c.crease_faces, 0.7);
  EXPECT_EQ(r.flatness.faces_above, 0);
  EXPECT_LE(r.statistics.distance.max, 1e-4);
}

// Where the rows along the 90° fold meet the plate's rim, reshaping leaves the apex of a rim
// sliver on the rim without a boundary edge of its own. Planarization keeps it there like the
// rim's vertices; left free, it was pushed off the plate up to the distance limit (0.5 %).
TEST(PipelineBricks, SliverApexOnTheRimStaysOnTheSurface) {
  const TriMesh in = make_folded_plate(1, 40, 90);
  PipelineOptions opt;
  opt.field.align_features = true;
  const PipelineResult r = run_pipeline(to_poly_mesh(in), opt);
  EXPECT_EQ(r.flatness.faces_above, 0);
  EXPECT_LE(r.statistics.distance.max, 0.1);  // % of the diagonal
}

}  // namespace
