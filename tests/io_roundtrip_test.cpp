// Stage 0 I/O: write → read round trips for every format, and OpenMesh as an independent
// reader of what we write (compared through the adapter in io/openmesh.h).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "io/openmesh.h"
#include "io/validate.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {

std::string tmp_path(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("dupin_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Triangle soup of m as validation would produce it, positions rounded to float32.
PolyMesh triangulated(const PolyMesh& m) {
  ValidateOptions o;
  o.weld_tolerance = 0;
  o.drop_unreferenced = false;
  o.fix_orientation = false;
  auto v = validate_mesh(m, o);
  return to_poly_mesh(v.mesh);
}

// Compares a triangle mesh read back from a lossy / reordering format with the original's
// triangulation: vertices matched by position within tol, faces equal up to order.
void expect_same_triangles(const PolyMesh& got, const PolyMesh& want_poly, double tol, double* err = nullptr) {
  PolyMesh want = triangulated(want_poly);
  auto vg = validate_mesh(got, {.fix_orientation = false});
  ASSERT_EQ(vg.mesh.num_vertices(), want.num_vertices());
  ASSERT_EQ(vg.mesh.num_faces(), want.num_faces());
  auto map = match_vertices(vg.mesh.V, want.V, tol, err);
  EXPECT_EQ(canonical_faces(vg.mesh.F, map), canonical_faces(want.F));
}

}  // namespace

TEST(IoRoundTrip, ObjKeepsNgonsAndExactCoordinates) {
  auto m = mixed_mesh();
  auto s = write_mesh_to_memory(m, MeshFormat::Obj);
  expect_identical(read_mesh_from_memory(s, MeshFormat::Obj), m);
}

TEST(IoRoundTrip, OffKeepsNgonsAndExactCoordinates) {
  auto m = mixed_mesh();
  auto s = write_mesh_to_memory(m, MeshFormat::Off);
  expect_identical(read_mesh_from_memory(s, MeshFormat::Off), m);
}

TEST(IoRoundTrip, PlyAsciiAndBinaryWithFaceAttributes) {
  auto m = mixed_mesh();
  FaceAttributes attr;
  for (int f = 0; f < m.num_faces(); ++f) {
    attr.planarity.push_back(0.125 * f + 1e-3);
    attr.color.push_back({uint8_t(10 * f), uint8_t(255 - f), uint8_t(7 * f + 1)});
  }
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    auto s = write_mesh_to_memory(m, MeshFormat::Ply, attr, {.binary = binary});
    EXPECT_EQ(s.find("format binary_little_endian") != std::string::npos, binary);
    FaceAttributes back;
    expect_identical(read_mesh_from_memory(s, MeshFormat::Ply, &back), m);
    ASSERT_EQ(back.planarity.size(), attr.planarity.size());
    ASSERT_EQ(back.color.size(), attr.color.size());
    for (int f = 0; f < m.num_faces(); ++f) {
      EXPECT_NEAR(back.planarity[f], attr.planarity[f], 1e-6);  // stored as float
      EXPECT_EQ(back.color[f], attr.color[f]);
    }
    // Without attributes the header has no such properties and still round-trips.
    auto plain = write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = binary});
    EXPECT_EQ(plain.find("planarity"), std::string::npos);
    expect_identical(read_mesh_from_memory(plain, MeshFormat::Ply), m);
  }
}

TEST(IoRoundTrip, PlyFacesWithMoreThan255Corners) {
  PolyMesh m;
  const int n = 300;
  std::vector<int> f;
  for (int i = 0; i < n; ++i) {
    m.V.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0);
    f.push_back(i);
  }
  m.F = {f};
  for (bool binary : {false, true}) expect_identical(read_mesh_from_memory(write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = binary}), MeshFormat::Ply), m);
}

TEST(IoRoundTrip, StlAsciiIsExactBinaryIsFloat) {
  auto m = mixed_mesh();
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    auto s = write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = binary});
    auto back = read_mesh_from_memory(s, MeshFormat::Stl);
    // STL stores 3 unshared corners per triangle: 5 + 2·2 + 4 + 3 = ... triangles of the input.
    int tris = 0;
    for (const auto& f : m.F) tris += static_cast<int>(f.size()) - 2;
    EXPECT_EQ(back.num_faces(), tris);
    EXPECT_EQ(back.num_vertices(), 3 * tris);
    double err = 0;
    expect_same_triangles(back, m, binary ? 1e-5 : 0.0, &err);
    if (!binary) { EXPECT_EQ(err, 0.0); }
  }
}

TEST(IoRoundTrip, DracoLosslessAndQuantized) {
  auto m = mixed_mesh();
  {
    auto s = write_mesh_to_memory(m, MeshFormat::Draco);
    EXPECT_EQ(s.substr(0, 5), "DRACO");
    double err = 1;
    expect_same_triangles(read_mesh_from_memory(s, MeshFormat::Draco), m, 1e-5, &err);
    EXPECT_LE(err, 2e-6);  // float32 of coordinates up to ~22
  }
  {
    // 20 bits over a 22-unit box: step 2.1e-5, error at most half a step per axis.
    auto s = write_mesh_to_memory(m, MeshFormat::Draco, {}, {.draco_quantization_bits = 20});
    double err = 1;
    expect_same_triangles(read_mesh_from_memory(s, MeshFormat::Draco), m, 3e-5, &err);
    EXPECT_GT(err, 0.0);  // really quantized
  }
}

TEST(IoRoundTrip, DracoOnGeneratedSphere) {
  auto sphere = to_poly_mesh(make_sphere(1.0, 16));  // 320 faces
  auto s = write_mesh_to_memory(sphere, MeshFormat::Draco);
  double err = 1;
  expect_same_triangles(read_mesh_from_memory(s, MeshFormat::Draco), sphere, 1e-6, &err);
  EXPECT_LE(err, 2e-7);
}

TEST(IoRoundTrip, JsonKeepsNgonsAndExactCoordinates) {
  auto m = mixed_mesh();
  auto s = write_mesh_to_memory(m, MeshFormat::Json);
  expect_identical(read_mesh_from_memory(s, MeshFormat::Json), m);
  expect_identical(mesh_from_json(mesh_to_json(m)), m);
  EXPECT_EQ(sniff_format(s), MeshFormat::Json);
}

TEST(IoRoundTrip, FilesByExtension) {
  auto m = mixed_mesh();
  for (const char* ext : {"obj", "off", "ply", "json"}) {
    SCOPED_TRACE(ext);
    std::string p = tmp_path(std::string("mixed.") + ext);
    write_mesh(p, m);
    expect_identical(read_mesh(p), m);
  }
  for (const char* ext : {"stl", "drc"}) {
    std::string p = tmp_path(std::string("mixed.") + ext);
    write_mesh(p, m);
    expect_same_triangles(read_mesh(p), m, 1e-5);
  }
  // Unknown extension on read: the content decides.
  std::string p = tmp_path("mixed.mesh");
  {
    std::ofstream o(p, std::ios::binary);
    o << write_mesh_to_memory(m, MeshFormat::Off);
  }
  expect_identical(read_mesh(p), m);
  EXPECT_THROW(write_mesh(tmp_path("x.unknown"), m), IOError);
  EXPECT_THROW(read_mesh(tmp_path("does_not_exist.obj")), IOError);
}

TEST(IoRoundTrip, UvAndLineObj) {
  TriMesh t;
  t.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  t.F = {{0, 1, 2}};
  std::string p = tmp_path("uv.obj");
  write_obj_with_uv(p, t, {{Vec2(0, 0), Vec2(0.5, 0), Vec2(0, 0.25)}});
  auto back = read_mesh(p);
  ASSERT_EQ(back.num_faces(), 1);
  EXPECT_EQ(back.F[0], (std::vector<int>{0, 1, 2}));
  std::ifstream in(p);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_TRUE(contains(text, "vt 0.5 0\n"));
  EXPECT_TRUE(contains(text, "f 1/1 2/2 3/3\n"));
  EXPECT_THROW(write_obj_with_uv(p, t, {}), IOError);

  std::string q = tmp_path("lines.obj");
  write_lines_obj(q, {{Vec3(0, 0, 0), Vec3(1, 2, 3)}, {Vec3(4, 5, 6), Vec3(7, 8, 9)}});
  auto lines = read_mesh(q);
  EXPECT_EQ(lines.num_vertices(), 4);
  EXPECT_EQ(lines.num_faces(), 0);
  EXPECT_EQ(lines.V[3], Vec3(7, 8, 9));
  std::ifstream lin(q);
  std::string ltext((std::istreambuf_iterator<char>(lin)), {});
  EXPECT_TRUE(contains(ltext, "l 1 2\nl 3 4\n"));
}

// OpenMesh, an independent implementation, must read what we write (manifold input, since
// OpenMesh drops faces it cannot add to its half-edge structure).
TEST(IoRoundTrip, OpenMeshReadsOurFiles) {
  auto m = to_poly_mesh(make_torus(3.0, 1.0, 24, 12));
  for (auto [fmt, ext, binary] : {std::tuple{MeshFormat::Obj, "obj", false}, {MeshFormat::Off, "off", false},
                                  {MeshFormat::Ply, "ply", false}, {MeshFormat::Ply, "ply", true},
                                  {MeshFormat::Stl, "stl", false}, {MeshFormat::Stl, "stl", true}}) {
    SCOPED_TRACE(std::string(ext) + (binary ? " binary" : " ascii"));
    std::string p = tmp_path(std::string("om.") + ext);
    write_mesh(p, m, {}, {.binary = binary});
    OpenMesh::PolyMesh_ArrayKernelT<> om;
    OpenMesh::IO::Options opt;
    if (binary) opt += OpenMesh::IO::Options::Binary;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(om, p, opt));
    EXPECT_EQ(static_cast<int>(om.n_faces()), m.num_faces());
    EXPECT_EQ(static_cast<int>(om.n_vertices()), m.num_vertices());  // OpenMesh welds STL
    const PolyMesh back = from_openmesh(om);
    const auto map = match_vertices(back.V, m.V, 1e-5);
    EXPECT_EQ(canonical_faces(back.F, map), canonical_faces(m.F));  // same faces, same orientation
  }
}
