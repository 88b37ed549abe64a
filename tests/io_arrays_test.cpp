// Flat-array adapters (io/arrays.h): exact round trips on every generated shape and on polygons,
// and every malformed array named by its element.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/errors.h"
#include "generate/generators.h"
#include "io/arrays.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {
class ArrayShapes : public ::testing::TestWithParam<std::string> {};
}  // namespace

TEST_P(ArrayShapes, RoundTripIsExact) {
  const TriMesh t = generate_shape(GetParam(), {.resolution = 12});
  const MeshArrays a = to_arrays(t);
  ASSERT_EQ(a.xyz.size(), 3 * t.V.size());
  ASSERT_EQ(a.offsets.size(), t.F.size() + 1);
  EXPECT_EQ(a.xyz[3], t.V[1].x());
  EXPECT_EQ(a.corners[5], t.F[1][2]);
  const TriMesh back = tri_mesh_from_arrays(a.xyz, a.corners);
  EXPECT_EQ(back.V, t.V);
  EXPECT_EQ(back.F, t.F);
  // The polygon path sees the same arrays.
  expect_identical(poly_mesh_from_arrays(a), to_poly_mesh(t));
  const MeshArrays p = to_arrays(to_poly_mesh(t));
  EXPECT_EQ(p.xyz, a.xyz);
  EXPECT_EQ(p.corners, a.corners);
  EXPECT_EQ(p.offsets, a.offsets);
}

INSTANTIATE_TEST_SUITE_P(Generated, ArrayShapes, ::testing::ValuesIn(generator_names()),
                         [](const auto& shape) { return shape.param; });

TEST(MeshArrays, PolygonsRoundTripExactly) {
  const PolyMesh m = mixed_mesh();
  const MeshArrays a = to_arrays(m);
  EXPECT_EQ(a.offsets, (std::vector<int>{0, 4, 8, 11, 14, 18, 24, 29}));
  expect_identical(poly_mesh_from_arrays(a.xyz, a.corners, a.offsets), m);
}

TEST(MeshArrays, EmptyMeshes) {
  EXPECT_EQ(poly_mesh_from_arrays({}, {}, {}).num_vertices(), 0);
  const PolyMesh points = poly_mesh_from_arrays(std::vector<double>{1, 2, 3}, {}, std::vector<int>{0});
  EXPECT_EQ(points.num_vertices(), 1);
  EXPECT_EQ(points.num_faces(), 0);
}

TEST(MeshArrays, MalformedArraysAreNamed) {
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};  // 4 vertices
  const std::vector<int> quad_tri = {0, 1, 2, 3, 0, 2, 3};
  auto field = [&](std::vector<double> x, std::vector<int> c, std::vector<int> o) {
    return expect_error<InvalidInput>([&] { poly_mesh_from_arrays(x, c, o); }).field();
  };
  EXPECT_NO_THROW(poly_mesh_from_arrays(xyz, quad_tri, std::vector<int>{0, 4, 7}));
  EXPECT_EQ(field({0, 0, 0, 1}, quad_tri, {0, 4, 7}), "xyz");
  EXPECT_EQ(field(xyz, quad_tri, {1, 4, 7}), "offsets[0]");
  EXPECT_EQ(field(xyz, quad_tri, {0, 5, 7}), "offsets[2]");     // second face: 2 corners
  EXPECT_EQ(field(xyz, quad_tri, {0, 4, 2, 7}), "offsets[2]");  // decreasing
  EXPECT_EQ(field(xyz, quad_tri, {0, 4}), "offsets[1]");        // does not end at corners.size()
  EXPECT_EQ(field(xyz, quad_tri, {}), "offsets");
  EXPECT_EQ(field(xyz, {0, 1, 2, 3, 0, 2, 4}, {0, 4, 7}), "corners[6]");
  EXPECT_EQ(field(xyz, {0, 1, -1, 3, 0, 2, 3}, {0, 4, 7}), "corners[2]");
  const auto e = expect_error<InvalidInput>([&] { tri_mesh_from_arrays(xyz, std::vector<int>{0, 1, 2, 0}); });
  EXPECT_EQ(e.field(), "triangles");
  const auto r = expect_error<InvalidInput>([&] { tri_mesh_from_arrays(xyz, std::vector<int>{0, 1, 4}); });
  EXPECT_EQ(r.field(), "triangles[2]");
  EXPECT_TRUE(contains(r.what(), "there are 4")) << r.what();
}
