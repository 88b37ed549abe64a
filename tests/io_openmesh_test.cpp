// OpenMesh adapters (io/openmesh.h): exact round trips on every generated shape in both
// directions and both OpenMesh kernels, handle order kept, and the faces OpenMesh cannot take
// (or a TriMesh cannot) named.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "generate/generators.h"
#include "io/openmesh.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {

using OmPolyD = OpenMesh::PolyMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
using OmTriD = OpenMesh::TriMesh_ArrayKernelT<OpenMesh::DefaultTraitsDouble>;
using OmPoly = OpenMesh::PolyMesh_ArrayKernelT<>;
using OmTri = OpenMesh::TriMesh_ArrayKernelT<>;

template <class OM>
std::vector<std::vector<int>> om_faces(const OM& om) {
  std::vector<std::vector<int>> F;
  for (auto fh : om.faces()) {
    auto& f = F.emplace_back();
    for (auto vh : om.fv_range(fh)) f.push_back(vh.idx());
  }
  return F;
}

//! Face-vertex sequences and points of two OpenMesh meshes are the same, exactly.
template <class OM>
void expect_same_openmesh(const OM& a, const OM& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto vh : a.vertices()) EXPECT_EQ(a.point(vh), b.point(b.vertex_handle(vh.idx()))) << "vertex " << vh.idx();
  EXPECT_EQ(om_faces(a), om_faces(b));
}

class OpenMeshShapes : public ::testing::TestWithParam<std::string> {
 protected:
  TriMesh shape() const { return generate_shape(GetParam(), {.resolution = 12}); }
};

}  // namespace

TEST_P(OpenMeshShapes, DupinToOpenMeshAndBackIsExact) {
  const TriMesh t = shape();
  const PolyMesh p = to_poly_mesh(t);
  const OmPolyD om = to_openmesh<OmPolyD>(p);
  // Handles in dupin's order, corners starting where dupin's faces start.
  ASSERT_EQ(int(om.n_vertices()), t.num_vertices());
  EXPECT_EQ(om_faces(om), p.F);
  expect_identical(from_openmesh(om), p);

  const OmTriD omt = to_openmesh<OmTriD>(t);
  EXPECT_EQ(om_faces(omt), p.F);
  const TriMesh back = tri_mesh_from_openmesh(omt);
  EXPECT_EQ(back.V, t.V);
  EXPECT_EQ(back.F, t.F);
  EXPECT_EQ(tri_mesh_from_openmesh(om).F, t.F);  // a triangles-only poly kernel converts too
}

TEST_P(OpenMeshShapes, OpenMeshToDupinAndBackIsExactWithFloatPoints) {
  // The default traits store float: dupin → OpenMesh rounds, OpenMesh → dupin → OpenMesh does not.
  const TriMesh t = shape();
  const OmPoly om = to_openmesh(to_poly_mesh(t));
  for (int v = 0; v < t.num_vertices(); ++v)
    ASSERT_EQ(om.point(om.vertex_handle(v)), OmPoly::Point(float(t.V[v].x()), float(t.V[v].y()), float(t.V[v].z())));
  expect_same_openmesh(to_openmesh(from_openmesh(om)), om);
  const OmTri omt = to_openmesh(t);
  expect_same_openmesh(to_openmesh(tri_mesh_from_openmesh(omt)), omt);
}

TEST_P(OpenMeshShapes, ConnectivityAgrees) {
  // OpenMesh's own half-edge structure sees the same surface: Euler characteristic and boundary.
  const TriMesh t = shape();
  const TriTopology topo = build_topology(t);
  const OmTriD om = to_openmesh<OmTriD>(t);
  EXPECT_EQ(int(om.n_vertices()) - int(om.n_edges()) + int(om.n_faces()), euler_characteristic(t, topo));
  int boundary_edges = 0;
  for (auto eh : om.edges()) boundary_edges += om.is_boundary(eh);
  int dupin_boundary = 0;
  for (const auto& loop : topo.boundary_loops) dupin_boundary += int(loop.size());
  EXPECT_EQ(boundary_edges, dupin_boundary);
}

INSTANTIATE_TEST_SUITE_P(Generated, OpenMeshShapes, ::testing::ValuesIn(generator_names()),
                         [](const auto& shape) { return shape.param; });

TEST(OpenMeshAdapter, PolygonsRoundTripExactly) {
  // Quads, triangles, a concave hexagon and a pentagon with long decimal coordinates.
  const PolyMesh m = mixed_mesh();
  const OmPolyD om = to_openmesh<OmPolyD>(m);
  EXPECT_EQ(om_faces(om), m.F);
  expect_identical(from_openmesh(om), m);
}

TEST(OpenMeshAdapter, NonTriangleIntoTriMeshIsAnError) {
  const OmPolyD om = to_openmesh<OmPolyD>(mixed_mesh());  // face 0 is a quad
  const auto e = expect_error<InvalidInput>([&] { tri_mesh_from_openmesh(om); });
  EXPECT_EQ(e.field(), "faces[0]");
  EXPECT_TRUE(contains(e.what(), "4 corners")) << e.what();
  // Into an OpenMesh TriMesh too: OpenMesh would fan-split the quad without a word.
  const auto e2 = expect_error<InvalidInput>([&] { to_openmesh<OmTri>(mixed_mesh()); });
  EXPECT_EQ(e2.field(), "faces[0]");
}

TEST(OpenMeshAdapter, BadFacesAreNamed) {
  PolyMesh m = mixed_mesh();
  m.F[3] = {3, 7, 99};
  EXPECT_EQ(expect_error<InvalidInput>([&] { to_openmesh(m); }).field(), "faces[3]");
  m.F[3] = {3, 7, 3};
  EXPECT_TRUE(contains(expect_error<InvalidInput>([&] { to_openmesh(m); }).what(), "repeats vertex 3"));
  m.F[3] = {3, 7};
  EXPECT_EQ(expect_error<InvalidInput>([&] { to_openmesh(m); }).field(), "faces[3]");
}

TEST(OpenMeshAdapter, NonManifoldFaceIsATopologyError) {
  // A third triangle on edge (0, 1): OpenMesh's half-edge structure has no room for it.
  PolyMesh fin;
  fin.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  fin.F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const auto e = expect_error<TopologyError>([&] { to_openmesh(fin); });
  EXPECT_EQ(e.field(), "faces[2]");
}

TEST(OpenMeshAdapter, DeletedElementsAreSkipped) {
  OmPolyD om = to_openmesh<OmPolyD>(to_poly_mesh(make_sphere(1.0, 8)));
  const int nv = int(om.n_vertices()), nf = int(om.n_faces());
  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  // Deleting every face around vertex 0 deletes the vertex too: the rest is renumbered.
  const auto p1 = om.point(om.vertex_handle(1));
  const Vec3 first_kept(p1[0], p1[1], p1[2]);
  std::vector<OpenMesh::FaceHandle> around;
  for (auto fh : om.vf_range(om.vertex_handle(0))) around.push_back(fh);
  for (auto fh : around) om.delete_face(fh, true);
  const PolyMesh m = from_openmesh(om);
  EXPECT_EQ(m.num_faces(), nf - int(around.size()));
  EXPECT_EQ(m.num_vertices(), nv - 1);
  EXPECT_EQ(m.V[0], first_kept);
  for (const auto& f : m.F)
    for (int v : f) ASSERT_TRUE(v >= 0 && v < m.num_vertices());
  // Garbage collection compacts in its own order (it moves the last elements into the holes):
  // the same mesh up to renumbering.
  om.garbage_collection();
  const PolyMesh collected = from_openmesh(om);
  ASSERT_EQ(collected.num_vertices(), m.num_vertices());
  const auto map = match_vertices(collected.V, m.V, 0.0);
  EXPECT_EQ(canonical_faces(collected.F, map), canonical_faces(m.F));
}
