// Stage 0 validation: one crafted bad mesh per rule (error type + the element it names), every
// repair (listed in the report, result checked by invariants), and load + validate speed.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <numeric>
#include <random>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "io/validate.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {

PolyMesh triangle_pair() {  // unit square as two triangles
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.F = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// n×n grid of quads in z = 0, (n+1)² shared vertices, CCW seen from +z.
PolyMesh quad_grid(int n) {
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.emplace_back(double(i) / n, double(j) / n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int a = j * (n + 1) + i;
      m.F.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (const auto& f : m.F) v += m.V[f[0]].dot(m.V[f[1]].cross(m.V[f[2]])) / 6;
  return v;
}

double polygon_area(const PolyMesh& m, const std::vector<int>& f) {  // planar, in z = const
  double a = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const Vec3 &p = m.V[f[i]], &q = m.V[f[(i + 1) % f.size()]];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

}  // namespace

// ---------------------------------------------------------------------------------- rejections

TEST(IoValidate, NonFiniteCoordinates) {
  auto m = triangle_pair();
  m.V[2].y() = std::nan("");
  auto e = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "vertices[2]");
  EXPECT_TRUE(contains(e.what(), "vertices[2]") && contains(e.what(), "non-finite")) << e.what();
  m.V[2].y() = 1;
  m.V[3].z() = -INFINITY;
  EXPECT_EQ(expect_error<InvalidInput>([&] { validate_mesh(m); }).field(), "vertices[3]");
  // NaN read from a file reaches validation (the reader does not hide it).
  auto r = read_mesh_from_memory("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::Obj);
  EXPECT_EQ(expect_error<InvalidInput>([&] { validate_mesh(r); }).field(), "vertices[1]");
  // Finite but so large that the bounding box overflows.
  auto big = triangle_pair();
  big.V[0] = Vec3(-1e308, 0, 0);
  big.V[2] = Vec3(1e308, 1e308, 0);
  EXPECT_THROW(validate_mesh(big), InvalidInput);
}

// One stray vertex at 1e12 stretches the bounding box so the weld merges the rest: the
// error names that vertex, not only "no faces left"; a mesh that is merely far from the origin
// or large has no outlier.
TEST(IoValidate, FarOutlierVertexIsNamed) {
  auto m = quad_grid(8);
  m.V[17] = Vec3(1e12, 1e12, 1e12);
  auto e = expect_error<TopologyError>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "vertices[17]");
  EXPECT_TRUE(contains(e.what(), "vertices[17] at (1e+12, 1e+12, 1e+12)") && contains(e.what(), "outlier")) << e.what();
  auto far = quad_grid(8);
  for (auto& v : far.V) v = v * 1e9 + Vec3(1e12, 0, 0);
  auto r = validate_mesh(far);
  for (const auto& x : r.report.repairs) EXPECT_FALSE(contains(x.message, "outlier")) << x.message;
}

TEST(IoValidate, IndexOutOfRangeAndNegative) {
  auto m = triangle_pair();
  m.F[1][2] = 4;
  auto e = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "faces[1][2]");
  EXPECT_TRUE(contains(e.what(), "faces[1][2] = 4 is out of range")) << e.what();
  m.F[1][2] = 3;
  m.F[0][1] = -1;
  auto n = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_EQ(n.field(), "faces[0][1]");
  EXPECT_TRUE(contains(n.what(), "negative")) << n.what();
}

TEST(IoValidate, RepeatedIndexInAFace) {
  auto m = triangle_pair();
  m.V.emplace_back(2, 2, 0);
  m.F.push_back({1, 4, 1, 2});  // vertex 1 twice, not adjacent
  auto e = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "faces[2]");
  EXPECT_TRUE(contains(e.what(), "vertex 1 twice")) << e.what();
}

TEST(IoValidate, FaceWithTooFewVertices) {
  auto m = triangle_pair();
  m.F.push_back({0, 1});
  EXPECT_EQ(expect_error<InvalidInput>([&] { validate_mesh(m); }).field(), "faces[2]");
}

TEST(IoValidate, EmptyMesh) {
  PolyMesh m;
  EXPECT_THROW(validate_mesh(m), InvalidInput);
  EXPECT_TRUE(contains(expect_error<InvalidInput>([&] { validate_mesh(m); }).what(), "empty"));
  // A point cloud: its vertices are counted, the missing faces named.
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  auto e = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_TRUE(contains(e.what(), "has 2 vertices and no faces")) << e.what();
  EXPECT_EQ(e.field(), "faces");
  // Everything degenerate: nothing left after repairs.
  PolyMesh d;
  d.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  d.F = {{0, 1, 2}};
  EXPECT_THROW(validate_mesh(d), TopologyError);
}

TEST(IoValidate, FaceLimitCountsTrianglesAfterTriangulation) {
  auto g = quad_grid(2);  // 4 quads → 8 triangles
  EXPECT_NO_THROW(validate_mesh(g, {.max_faces = 8}));
  auto e = expect_error<TooLarge>([&] { validate_mesh(g, {.max_faces = 7}); });
  EXPECT_TRUE(contains(e.what(), "8 triangles")) << e.what();
  EXPECT_THROW(validate_mesh(g, {.max_faces = 3}), TooLarge);
}

TEST(IoValidate, NonManifoldEdge) {
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0), Vec3(0.5, 0, 1)};
  m.F = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  auto e = expect_error<TopologyError>([&] { validate_mesh(m); });
  EXPECT_TRUE(contains(e.what(), "edge (0, 1)")) << e.what();
  EXPECT_TRUE(contains(e.what(), "faces[0]") && contains(e.what(), "faces[1]") && contains(e.what(), "faces[2]"))
      << e.what();
  EXPECT_TRUE(contains(e.what(), "non-manifold")) << e.what();
}

TEST(IoValidate, BowTieDetectedOrSplit) {
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(2, 2, 0), Vec3(1, 2, 0)};
  m.F = {{0, 1, 2}, {2, 3, 4}};  // two triangles meeting only at vertex 2
  auto e = expect_error<TopologyError>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "vertices[2]");
  EXPECT_TRUE(contains(e.what(), "bow-tie")) << e.what();

  auto v = validate_mesh(m, {.split_nonmanifold_vertices = true});
  EXPECT_EQ(v.mesh.num_vertices(), 6);
  EXPECT_EQ(v.report.components, 2);
  EXPECT_EQ(v.report.boundary_loops, 2);
  const Repair* r = find_repair(v.report, "split_nonmanifold_vertex");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 1);
  EXPECT_TRUE(contains(r->message, "vertices[2]")) << r->message;
  // Both copies of the split vertex come from input vertex 2.
  int copies = 0;
  for (int s : v.source_vertex) copies += s == 2;
  EXPECT_EQ(copies, 2);
}

TEST(IoValidate, BowTieBetweenClosedSurfaces) {
  // Two tetrahedra sharing one apex: each fan is closed, the vertex still is non-manifold.
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, -1), Vec3(-1, 1, -1), Vec3(-1, -1, -1),
         Vec3(1, 0, 1), Vec3(-1, 1, 1), Vec3(-1, -1, 1)};
  m.F = {{1, 2, 3}, {0, 2, 1}, {0, 3, 2}, {0, 1, 3}, {4, 6, 5}, {0, 4, 5}, {0, 5, 6}, {0, 6, 4}};
  EXPECT_EQ(expect_error<TopologyError>([&] { validate_mesh(m); }).field(), "vertices[0]");
}

TEST(IoValidate, MoebiusStripIsUnorientable) {
  PolyMesh m;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    double t = 2 * M_PI * i / n, w = 0.3;
    Vec3 c(std::cos(t), std::sin(t), 0), d(std::cos(t / 2) * std::cos(t), std::cos(t / 2) * std::sin(t), std::sin(t / 2));
    m.V.push_back(c + w * d);
    m.V.push_back(c - w * d);
  }
  for (int i = 0; i < n; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    m.F.push_back({a, c, d, b});
  }
  auto e = expect_error<TopologyError>([&] { validate_mesh(m); });
  EXPECT_TRUE(contains(e.what(), "not orientable")) << e.what();
  EXPECT_TRUE(contains(e.field(), "faces[")) << e.field();
  // Without the twist it is an annulus: fine, two boundary loops, χ = 0.
  m.F.back() = {2 * (n - 1), 0, 1, 2 * (n - 1) + 1};
  auto v = validate_mesh(m);
  EXPECT_EQ(v.report.boundary_loops, 2);
  EXPECT_EQ(v.report.euler_characteristic, 0);
}

// ------------------------------------------------------------------------------------- repairs

TEST(IoValidate, WeldJoinsRhinoStyleSplitQuadStrip) {
  // Three quads, each with its own 4 vertices (split at every seam, jittered 1e-10).
  PolyMesh m;
  for (int q = 0; q < 3; ++q) {
    double j = 1e-10 * (q + 1);
    int b = m.num_vertices();
    m.V.emplace_back(q + j, 0, 0);
    m.V.emplace_back(q + 1 - j, 0, j);
    m.V.emplace_back(q + 1, 1 + j, 0);
    m.V.emplace_back(q - j, 1, -j);
    m.F.push_back({b, b + 1, b + 2, b + 3});
  }
  auto v = validate_mesh(m);
  EXPECT_EQ(v.mesh.num_vertices(), 8);
  EXPECT_EQ(v.mesh.num_faces(), 6);
  EXPECT_EQ(v.report.components, 1);
  EXPECT_EQ(v.report.boundary_loops, 1);
  EXPECT_EQ(v.report.euler_characteristic, 1);
  const Repair* w = find_repair(v.report, "weld");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 4);
  ASSERT_NE(find_repair(v.report, "triangulate"), nullptr);
  EXPECT_EQ(find_repair(v.report, "triangulate")->count, 3);
  // Control: a gap far above the tolerance stays split.
  PolyMesh g = m;
  for (int i = 4; i < 12; ++i) g.V[i].x() += 1e-3 * (i / 4);
  EXPECT_EQ(validate_mesh(g).report.components, 3);
  // And a tolerance of zero welds only exact duplicates.
  EXPECT_EQ(validate_mesh(m, {.weld_tolerance = 0}).report.components, 3);
}

TEST(IoValidate, StlSoupOfClosedSurfaceBecomesClosedManifold) {
  auto sphere = make_sphere(1.0, 12);
  PolyMesh soup;
  for (const auto& f : sphere.F) {
    int b = soup.num_vertices();
    for (int k = 0; k < 3; ++k) soup.V.push_back(sphere.V[f[k]]);
    soup.F.push_back({b, b + 1, b + 2});
  }
  auto stl = read_mesh_from_memory(write_mesh_to_memory(soup, MeshFormat::Stl), MeshFormat::Stl);
  auto v = validate_mesh(stl);
  EXPECT_EQ(v.mesh.num_vertices(), sphere.num_vertices());
  EXPECT_EQ(v.mesh.num_faces(), sphere.num_faces());
  EXPECT_EQ(v.report.euler_characteristic, 2);
  EXPECT_EQ(v.report.boundary_loops, 0);
  EXPECT_GT(signed_volume(v.mesh), 0);
}

TEST(IoValidate, TriangulatesConcaveAndNonConvexPolygons) {
  // Concave arrow hexagon, a pentagon with a T-junction (collinear) vertex, an L-shaped octagon.
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(1, 0.5, 0), Vec3(0, 2, 0), Vec3(-0.5, 1, 0)};
  m.F = {{0, 1, 2, 3, 4, 5}};
  PolyMesh t;
  t.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0)};
  t.F = {{0, 1, 2, 3, 4}};
  PolyMesh l;
  l.V = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(0.5, 2, 0),
         Vec3(0, 2, 0), Vec3(0, 1, 0)};
  l.F = {{0, 1, 2, 3, 4, 5, 6, 7}};
  for (const PolyMesh* p : {&m, &t, &l}) {
    auto v = validate_mesh(*p);
    const int n = static_cast<int>(p->F[0].size());
    EXPECT_EQ(v.mesh.num_faces(), n - 2);
    double area = 0;
    for (int f = 0; f < v.mesh.num_faces(); ++f) {
      Vec3 nrm = (v.mesh.V[v.mesh.F[f][1]] - v.mesh.V[v.mesh.F[f][0]]).cross(v.mesh.V[v.mesh.F[f][2]] - v.mesh.V[v.mesh.F[f][0]]);
      EXPECT_GT(nrm.z(), 1e-9) << "triangle " << f << " is flipped or degenerate";  // same side as the polygon
      area += 0.5 * nrm.z();
    }
    EXPECT_NEAR(area, polygon_area(*p, p->F[0]), 1e-12);  // no overlap, no gap
    EXPECT_EQ(v.report.boundary_loops, 1);
    EXPECT_EQ(v.report.euler_characteristic, 1);
    EXPECT_EQ(find_repair(v.report, "drop_zero_area"), nullptr);
  }
  // Non-planar quad: two triangles, both facing the quad's side.
  PolyMesh q;
  q.V = {Vec3(0, 0, 0), Vec3(1, 0, 0.3), Vec3(1, 1, 0), Vec3(0, 1, 0.3)};
  q.F = {{0, 1, 2, 3}};
  auto vq = validate_mesh(q);
  ASSERT_EQ(vq.mesh.num_faces(), 2);
  for (int f = 0; f < 2; ++f) EXPECT_GT(face_normal(vq.mesh, f).z(), 0.5);
}

TEST(IoValidate, ConsecutiveRepeatsCollapsed) {
  auto m = triangle_pair();
  m.F[0] = {0, 1, 2, 2};  // Rhino's triangle stored as a quad
  auto v = validate_mesh(m);
  EXPECT_EQ(v.mesh.num_faces(), 2);
  const Repair* r = find_repair(v.report, "collapse_repeated_corner");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(contains(r->message, "faces[0]")) << r->message;
}

TEST(IoValidate, ZeroAreaAndDuplicateFacesDropped) {
  auto m = triangle_pair();
  m.V.emplace_back(2, 0, 0);
  m.F.push_back({1, 4, 0});  // collinear: zero area (sliver on the boundary)
  m.F.push_back({0, 2, 1});  // face 0 again, reversed
  m.F.push_back({2, 3, 0});  // face 1 again, rotated
  auto v = validate_mesh(m);
  EXPECT_EQ(v.mesh.num_faces(), 2);
  EXPECT_EQ(v.mesh.num_vertices(), 4);  // vertex 4 only used by the dropped face
  const Repair* z = find_repair(v.report, "drop_zero_area");
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(z->count, 1);
  EXPECT_TRUE(contains(z->message, "faces[2]")) << z->message;
  const Repair* d = find_repair(v.report, "drop_duplicate_face");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->count, 2);
  EXPECT_TRUE(contains(d->message, "faces[3]") && contains(d->message, "faces[4]")) << d->message;
  const Repair* u = find_repair(v.report, "drop_unreferenced");
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->count, 1);
}

TEST(IoValidate, FlippedFaceRepaired) {
  auto g = quad_grid(4);
  std::reverse(g.F[5].begin(), g.F[5].end());
  auto v = validate_mesh(g);
  const Repair* r = find_repair(v.report, "flip");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->count, 2);  // the quad's two triangles
  for (int f = 0; f < v.mesh.num_faces(); ++f) EXPECT_GT(face_normal(v.mesh, f).z(), 0.99) << f;
  EXPECT_EQ(v.report.euler_characteristic, 1);
  // The majority wins even if face 0 is the odd one.
  auto h = quad_grid(4);
  std::reverse(h.F[0].begin(), h.F[0].end());
  auto w = validate_mesh(h);
  EXPECT_EQ(find_repair(w.report, "flip")->count, 2);
  EXPECT_GT(face_normal(w.mesh, 0).z(), 0.99);
  // With repairs off, inconsistency is an error naming the faces.
  auto e = expect_error<TopologyError>([&] { validate_mesh(g, {.fix_orientation = false}); });
  EXPECT_TRUE(contains(e.what(), "faces[5]")) << e.what();
}

TEST(IoValidate, InwardClosedSurfaceTurnedOutward) {
  auto s = to_poly_mesh(make_sphere(1.0, 8));
  for (auto& f : s.F) std::reverse(f.begin(), f.end());
  auto v = validate_mesh(s);
  EXPECT_GT(signed_volume(v.mesh), 0);
  ASSERT_NE(find_repair(v.report, "orient_outward"), nullptr);
  EXPECT_EQ(find_repair(v.report, "flip"), nullptr);  // it was consistent, just inward
}

TEST(IoValidate, UnreferencedVerticesDroppedOrKept) {
  auto m = triangle_pair();
  m.V.insert(m.V.begin(), Vec3(5, 5, 5));  // vertex 0 unused
  for (auto& f : m.F)
    for (int& i : f) ++i;
  auto v = validate_mesh(m);
  EXPECT_EQ(v.mesh.num_vertices(), 4);
  EXPECT_EQ(v.source_vertex, (std::vector<int>{1, 2, 3, 4}));
  const Repair* r = find_repair(v.report, "drop_unreferenced");
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(contains(r->message, "vertices[0]")) << r->message;
  auto k = validate_mesh(m, {.drop_unreferenced = false});
  EXPECT_EQ(k.mesh.num_vertices(), 5);
  EXPECT_EQ(k.report.euler_characteristic, 1);  // isolated vertices do not count
}

TEST(IoValidate, SeveralComponentsCounted) {
  auto a = to_poly_mesh(make_sphere(1.0, 8));
  auto b = to_poly_mesh(make_torus(3.0, 1.0, 16, 8));
  PolyMesh m = a;
  int off = m.num_vertices();
  for (auto p : b.V) m.V.push_back(p + Vec3(10, 0, 0));
  for (auto f : b.F) {
    for (int& i : f) i += off;
    m.F.push_back(f);
  }
  auto v = validate_mesh(m);
  EXPECT_EQ(v.report.components, 2);
  EXPECT_EQ(v.report.euler_characteristic, 2 + 0);
  EXPECT_EQ(v.report.boundary_loops, 0);
  ASSERT_EQ(static_cast<int>(v.component.size()), v.mesh.num_faces());
  for (int f = 0; f < v.mesh.num_faces(); ++f)
    EXPECT_EQ(v.component[f], v.source_face[f] < a.num_faces() ? v.component[0] : 1 - v.component[0]);
  EXPECT_TRUE(v.report.repairs.empty());
}

TEST(IoValidate, CleanGeneratedShapesNeedNoRepair) {
  for (const auto& name : generator_names()) {
    SCOPED_TRACE(name);
    auto t = generate_shape(name, {.resolution = 12});
    auto v = validate_mesh(to_poly_mesh(t));
    EXPECT_TRUE(v.report.repairs.empty()) << v.report.repairs[0].kind << ": " << v.report.repairs[0].message;
    EXPECT_EQ(v.mesh.num_faces(), t.num_faces());
    EXPECT_EQ(v.mesh.F, t.F);  // already clean: nothing renumbered or reoriented
    EXPECT_EQ(v.report.components, 1);
  }
}

// ----------------------------------------------------------------------------------- speed

TEST(IoValidate, LoadAndValidate200kTriangles) {
  // Correctness at size; the speed is a bench/ column (t_read, t_validate), not asserted here.
  // Torus with 200k triangles as OBJ text, and as a binary STL soup (3 corners per triangle).
  auto torus = make_torus(3.0, 1.0, 500, 200);
  ASSERT_EQ(torus.num_faces(), 200000);
  auto poly = to_poly_mesh(torus);
  for (auto [fmt, name] : {std::pair{MeshFormat::Obj, "obj"}, {MeshFormat::Ply, "ply"}, {MeshFormat::Stl, "stl"}}) {
    std::string bytes = write_mesh_to_memory(poly, fmt);
    std::clock_t c0 = std::clock();
    auto t0 = std::chrono::steady_clock::now();
    auto raw = read_mesh_from_memory(bytes, fmt);
    auto t1 = std::chrono::steady_clock::now();
    auto v = validate_mesh(raw);
    auto t2 = std::chrono::steady_clock::now();
    double cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
    double read_s = std::chrono::duration<double>(t1 - t0).count();
    double val_s = std::chrono::duration<double>(t2 - t1).count();
    std::printf("[ timing ] %s %.1f MB: read %.3f s, validate %.3f s (wall), read + validate %.3f s CPU\n", name, bytes.size() / 1e6, read_s, val_s, cpu_s);
    EXPECT_EQ(v.mesh.num_faces(), 200000);
    EXPECT_EQ(v.mesh.num_vertices(), torus.num_vertices());
    EXPECT_EQ(v.report.euler_characteristic, 0);
    EXPECT_EQ(v.report.components, 1);
  }
}

TEST(IoValidate, PinchedFaceAfterWeldIsSplit) {
  // A hexagon whose corners 0 and 3 coincide (split vertex): two triangles touching at a point.
  PolyMesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(1e-12, 0, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0)};
  m.F = {{0, 1, 2, 3, 4, 5}};
  auto v = validate_mesh(m, {.split_nonmanifold_vertices = true});
  EXPECT_EQ(v.mesh.num_faces(), 2);
  ASSERT_NE(find_repair(v.report, "split_pinched_face"), nullptr);
  EXPECT_EQ(v.report.components, 2);
  // Without splitting the pinch point is a bow-tie.
  EXPECT_EQ(expect_error<TopologyError>([&] { validate_mesh(m); }).field(), "vertices[0]");
}

TEST(IoValidate, HugePolygons) {
  const int n = 3000;
  PolyMesh convex, star;
  std::vector<int> f;
  for (int i = 0; i < n; ++i) {
    double t = 2 * M_PI * i / n, r = i % 2 ? 0.5 : 1.0;
    convex.V.emplace_back(std::cos(t), std::sin(t), 0);
    star.V.emplace_back(r * std::cos(t), r * std::sin(t), 0);
    f.push_back(i);
  }
  convex.F = {f};
  star.F = {f};
  auto v = validate_mesh(convex);
  EXPECT_EQ(v.mesh.num_faces(), n - 2);
  EXPECT_EQ(v.report.euler_characteristic, 1);
  auto e = expect_error<InvalidInput>([&] { validate_mesh(star); });
  EXPECT_EQ(e.field(), "faces[0]");
  EXPECT_TRUE(contains(e.what(), "non-convex")) << e.what();
}

// Property test: random polygon soups (coincident points, repeated, flipped and fin faces) either
// fail with a dupin::Error or come out as a clean oriented manifold that maps back to the input.
TEST(IoValidate, RandomSoupsComeOutCleanOrFailCleanly) {
  std::mt19937 rng(7);
  int ok = 0, rejected = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    PolyMesh m;
    int nv = 4 + rng() % 12;
    for (int i = 0; i < nv; ++i)  // on a coarse lattice so that points coincide and align
      m.V.emplace_back(rng() % 3, rng() % 3, rng() % 2 * 0.5);
    int nf = 1 + rng() % 8;
    for (int f = 0; f < nf; ++f) {
      int n = 3 + rng() % 3;
      std::vector<int> face;
      for (int k = 0; k < n; ++k) face.push_back(rng() % nv);
      m.F.push_back(face);
    }
    ValidateOptions o;
    o.split_nonmanifold_vertices = rng() % 2;
    try {
      auto v = validate_mesh(m, o);
      ++ok;
      ASSERT_EQ(v.source_face.size(), v.mesh.F.size());
      ASSERT_EQ(v.source_vertex.size(), v.mesh.V.size());
      ASSERT_EQ(v.component.size(), v.mesh.F.size());
      for (int i = 0; i < v.mesh.num_vertices(); ++i) EXPECT_EQ(v.mesh.V[i], m.V[v.source_vertex[i]]);
      for (int f = 0; f < v.mesh.num_faces(); ++f) {
        const auto& t = v.mesh.F[f];
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(t[k] >= 0 && t[k] < v.mesh.num_vertices());
        EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        EXPECT_GT(face_area(v.mesh, f), 0);
        EXPECT_TRUE(v.component[f] >= 0 && v.component[f] < v.report.components);
        // Every triangle's corners are (welded) corners of its source face.
        for (int k = 0; k < 3; ++k) {
          bool found = false;
          for (int s : m.F[v.source_face[f]]) found |= (m.V[s] - v.mesh.V[t[k]]).norm() < 1e-6;
          EXPECT_TRUE(found);
        }
      }
      auto topo = build_topology(v.mesh);  // oriented manifold, or this throws
      EXPECT_EQ(v.report.euler_characteristic, euler_characteristic(v.mesh, topo));
    } catch (const Error&) {
      ++rejected;
    }
  }
  EXPECT_GT(ok, 100);
  EXPECT_GT(rejected, 100);
}
