// Connectivity of the compact half-edge TriMesh.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/mesh.h"

using namespace dupin;

namespace {
TriMesh tetrahedron() {
  TriMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.F = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}
TriMesh square() {  // two triangles, one boundary loop
  TriMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.F = {{0, 1, 2}, {0, 2, 3}};
  return m;
}
}  // namespace

TEST(TriTopology, ClosedTetrahedron) {
  auto m = tetrahedron();
  auto t = build_topology(m);
  EXPECT_EQ(t.num_edges(), 6);
  EXPECT_EQ(euler_characteristic(m, t), 2);
  EXPECT_TRUE(t.boundary_loops.empty());
  for (int h = 0; h < 12; ++h) {
    ASSERT_GE(t.opposite[h], 0);
    EXPECT_EQ(t.opposite[t.opposite[h]], h);
    EXPECT_EQ(tail_vertex(m, h), head_vertex(m, t.opposite[h]));
  }
  for (int v = 0; v < 4; ++v) EXPECT_EQ(outgoing_halfedges(m, t, v).size(), 3u);
}

TEST(TriTopology, BoundaryFanStartsAtBoundary) {
  auto m = square();
  auto t = build_topology(m);
  EXPECT_EQ(t.num_edges(), 5);
  EXPECT_EQ(euler_characteristic(m, t), 1);
  ASSERT_EQ(t.boundary_loops.size(), 1u);
  EXPECT_EQ(t.boundary_loops[0].size(), 4u);
  auto fan = outgoing_halfedges(m, t, 0);
  EXPECT_EQ(fan.size(), 2u);
  EXPECT_EQ(t.opposite[fan.front()], -1);
}

TEST(TriTopology, RejectsFlippedFaceNamingIt) {
  auto m = square();
  m.F[1] = {0, 3, 2};  // flipped: uses edge 2→0 in the same direction as face 0
  try {
    build_topology(m);
    FAIL() << "expected TopologyError";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("faces"), std::string::npos);
  }
}

TEST(Normalization, UnitDiagonal) {
  auto m = tetrahedron();
  for (auto& p : m.V) p = p * 40.0 + Vec3(5, 6, 7);
  auto n = compute_normalization(m.V);
  std::vector<Vec3> u;
  for (auto& p : m.V) u.push_back(n.to_unit(p));
  EXPECT_NEAR(bbox_diagonal(u), 1.0, 1e-12);
  EXPECT_NEAR((n.to_model(u[2]) - m.V[2]).norm(), 0.0, 1e-12);
}

TEST(MeshConversion, TriToPolyAndBack) {
  const TriMesh m = tetrahedron();
  const PolyMesh p = to_poly_mesh(m);
  ASSERT_EQ(p.num_faces(), 4);
  EXPECT_EQ(p.V, m.V);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(p.F[f], (std::vector<int>{m.F[f][0], m.F[f][1], m.F[f][2]}));
  const TriMesh back = to_tri_mesh(p);
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.F, m.F);
}

TEST(MeshConversion, NonTriangleIntoTriMeshIsNamed) {
  PolyMesh p = to_poly_mesh(square());
  p.F.push_back({0, 1, 2, 3});
  try {
    to_tri_mesh(p);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "faces[2]");
    EXPECT_NE(std::string(e.what()).find("4 corners"), std::string::npos) << e.what();
  }
}
