// User-given feature curves (features/given_curves.h): input vertex pairs through the
// validation's welds, polylines snapped to the mesh and joined along the edges nearest them, and
// the errors that name the offending item.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/errors.h"
#include "features/given_curves.h"
#include "io/validate.h"

using namespace dupin;

namespace {

// The square grid [0, n]² in z = 0, unit cells split along the (i, j)–(i+1, j+1) diagonal;
// vertex (i, j) is i + (n + 1) j.
PolyMesh grid(int n) {
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.emplace_back(i, j, 0);
  auto id = [n](int i, int j) { return i + (n + 1) * j; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.field();
  }
  return "no error";
}

}  // namespace

TEST(FeaturesGiven, InputPairsFollowTheWelds) {
  PolyMesh raw = grid(8);
  // Vertex (3, 3) twice: the faces of the upper half use a copy the validation welds away.
  const int copy = raw.num_vertices();
  raw.V.push_back(raw.V[3 + 9 * 3]);
  for (int f = raw.num_faces() / 2; f < raw.num_faces(); ++f)
    for (int& v : raw.F[f])
      if (v == 3 + 9 * 3) v = copy;
  const ValidatedMesh in = validate_mesh(raw);
  ASSERT_EQ(in.mesh.num_vertices(), 81);
  const auto edges = map_input_edges(in.mesh, in.topology, in.source_vertex, in.welded_onto,
                                     {{copy, 4 + 9 * 3}, {0, 1}});
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(in.mesh.V[edges[0][0]], Vec3(3, 3, 0));
  EXPECT_EQ(in.mesh.V[edges[0][1]], Vec3(4, 3, 0));
  // Not adjacent; the same vertex twice (welded); out of range.
  for (const auto& item : std::vector<std::pair<std::array<int, 2>, int>>{
           {{0, 11}, 1}, {{copy, 3 + 9 * 3}, 1}, {{0, 1000}, 1}, {{-1, 0}, 1}}) {
    const std::array<int, 2> pair = item.first;  // a plain local: lambdas cannot capture bindings in clang
    EXPECT_EQ(field_of([&] {
                map_input_edges(in.mesh, in.topology, in.source_vertex, in.welded_onto, {{0, 1}, pair});
              }),
              "params.feature_edges[" + std::to_string(item.second) + "]")
        << pair[0] << " " << pair[1];
  }
}

TEST(FeaturesGiven, PolylinesSnapAndRunAlongTheNearestEdges) {
  const TriMesh m = to_tri_mesh(grid(8));
  const TriTopology t = build_topology(m);
  // Along the row y = 2, a little off it and above the surface: exactly that row's edges.
  const MappedPolylines row = map_feature_polylines(m, t, {{Vec3(0.3, 2.1, 0.05), Vec3(7.8, 1.9, -0.05)}});
  ASSERT_EQ(row.chains.size(), 1u);
  std::vector<int> expected;
  for (int i = 0; i <= 8; ++i) expected.push_back(i + 9 * 2);
  EXPECT_EQ(row.chains[0], expected);
  EXPECT_EQ(row.edges.size(), 8u);
  // Along the diagonal: its edges, not a staircase of the same cost per length.
  const MappedPolylines diagonal = map_feature_polylines(m, t, {{Vec3(0, 0, 0), Vec3(2.4, 2.4, 0), Vec3(4, 4, 0)}});
  EXPECT_EQ(diagonal.chains[0], (std::vector<int>{0, 10, 20, 30, 40}));
  // A bend: the two straight runs meet at the snapped corner, every step an edge.
  const MappedPolylines bend = map_feature_polylines(m, t, {{Vec3(1, 1, 0), Vec3(6, 1, 0), Vec3(6, 6, 0)}});
  EXPECT_EQ(bend.chains[0].size(), 11u);
  for (size_t i = 0; i + 1 < bend.chains[0].size(); ++i) {
    const double d = (m.V[bend.chains[0][i + 1]] - m.V[bend.chains[0][i]]).norm();
    EXPECT_NEAR(d, 1.0, 1e-12) << i;
  }
}

TEST(FeaturesGiven, FarOrShortPolylinesNameTheirItem) {
  const TriMesh m = to_tri_mesh(grid(8));
  const TriTopology t = build_topology(m);
  // The diagonal is 11.3: 5 % of it is 0.57.
  EXPECT_EQ(field_of([&] { map_feature_polylines(m, t, {{Vec3(1, 1, 0), Vec3(2, 2, 0.5)}}); }), "no error");
  EXPECT_EQ(field_of([&] { map_feature_polylines(m, t, {{Vec3(1, 1, 0), Vec3(2, 2, 0)}, {Vec3(1, 1, 0), Vec3(2, 2, 0.7)}}); }),
            "params.feature_polylines[1][1]");
  EXPECT_EQ(field_of([&] { map_feature_polylines(m, t, {{Vec3(20, 1, 0), Vec3(2, 2, 0)}}); }),
            "params.feature_polylines[0][0]");
  EXPECT_EQ(field_of([&] { map_feature_polylines(m, t, {{Vec3(NAN, 1, 0), Vec3(2, 2, 0)}}); }),
            "params.feature_polylines[0][0]");
  EXPECT_EQ(field_of([&] { map_feature_polylines(m, t, {{Vec3(1, 1, 0)}}); }), "params.feature_polylines[0]");
}
