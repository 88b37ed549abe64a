// Stage 0 I/O: reader details (OBJ relative indices and corner syntax, comments, extra
// properties, byte order), errors that name what is wrong, format detection, and a mutation
// fuzz: readers must return or throw dupin::Error on any bytes, never crash or throw anything else.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "io/mesh_io.h"
#include "io/validate.h"
#include "io_test_util.h"

using namespace dupin;
using namespace dupin::test;

namespace {
RawMesh obj(const std::string& s) { return read_mesh_from_memory(s, MeshFormat::Obj); }
RawMesh off(const std::string& s) { return read_mesh_from_memory(s, MeshFormat::Off); }
RawMesh ply(const std::string& s) { return read_mesh_from_memory(s, MeshFormat::Ply); }
RawMesh stl(const std::string& s) { return read_mesh_from_memory(s, MeshFormat::Stl); }
const std::string kQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
}  // namespace

TEST(IoObj, CornerSyntaxAndRelativeIndices) {
  auto a = obj(kQuad + "vt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\n");
  auto b = obj(kQuad + "f 1//1 2//1 3//1\nf 1/1 3/1 4/1\n");
  auto c = obj(kQuad + "f -4 -3 -2 -1\n");
  auto d = obj("# comment\r\nv 0 0 0\r\nv 1 0 0 1.0\r\nv 1 1 0 0.5 0.5 0.5\r\n  f\t1 2 3 # trailing\r\ng grp\ns off\nusemtl x\n");
  EXPECT_EQ(a.F, (std::vector<std::vector<int>>{{0, 1, 2, 3}}));
  EXPECT_EQ(b.F, (std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(c.F, (std::vector<std::vector<int>>{{0, 1, 2, 3}}));
  EXPECT_EQ(d.F, (std::vector<std::vector<int>>{{0, 1, 2}}));
  EXPECT_EQ(d.V[2], Vec3(1, 1, 0));
  // Relative indices count from the vertices defined so far, not from the end of the file.
  auto e = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n");
  EXPECT_EQ(e.F, (std::vector<std::vector<int>>{{0, 1, 2}, {3, 4, 5}}));
  // Backslash continuation joins lines.
  auto f = obj(kQuad + "f 1 2 \\\r\n 3 \\\n4\nv 9 \\\n 8 7\n");
  EXPECT_EQ(f.F, (std::vector<std::vector<int>>{{0, 1, 2, 3}}));
  EXPECT_EQ(f.V.back(), Vec3(9, 8, 7));
  auto g = expect_error<IOError>([] { obj("v 0 0 \\\n0\nv 1 \\\n 0 0\nf 1 2 0\n"); });
  EXPECT_EQ(g.field(), "line 5");  // physical line numbers survive continuations
}

TEST(IoObj, ErrorsNameTheLine) {
  auto e0 = expect_error<IOError>([] { obj(kQuad + "\nf 0 1 2\n"); });
  EXPECT_TRUE(contains(e0.what(), "line 6")) << e0.what();
  EXPECT_TRUE(contains(e0.what(), "index 0")) << e0.what();
  auto e1 = expect_error<IOError>([] { obj(kQuad + "f -5 1 2\n"); });
  EXPECT_TRUE(contains(e1.what(), "line 5") && contains(e1.what(), "-5")) << e1.what();
  auto e2 = expect_error<IOError>([] { obj("v 1 2\n"); });
  EXPECT_TRUE(contains(e2.what(), "line 1") && contains(e2.what(), "3 numeric")) << e2.what();
  auto e3 = expect_error<IOError>([] { obj("v 1 2 x\n"); });
  EXPECT_EQ(e3.field(), "line 1");
  auto e4 = expect_error<IOError>([] { obj(kQuad + "f 1 2 three\n"); });
  EXPECT_TRUE(contains(e4.what(), "three")) << e4.what();
}

TEST(IoObj, KeepsBadFacesSoValidationCanNameThem) {
  // Out of range: the reader keeps it, validation names the corner.
  auto m = obj(kQuad + "f 1 2 3\nf 1 3 9\n");
  ASSERT_EQ(m.num_faces(), 2);
  auto e = expect_error<InvalidInput>([&] { validate_mesh(m); });
  EXPECT_EQ(e.field(), "faces[1][2]");
  // Three faces on one edge: OpenMesh would drop the third, we keep it.
  auto fin = obj(kQuad + "v 0.5 0.5 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  ASSERT_EQ(fin.num_faces(), 3);
  EXPECT_THROW(validate_mesh(fin), TopologyError);
}

TEST(IoOff, VariantsCommentsColours) {
  auto a = off("OFF\n# a comment\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n\n0 1 0\n3 0 1 2 255 0 0\n3 0 2 3\n");
  EXPECT_EQ(a.F, (std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}}));
  auto b = off("COFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n");
  EXPECT_EQ(b.V[1], Vec3(1, 0, 0));
  auto c = off("4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 3 0 3\n3 0 1 2\n");
  EXPECT_EQ(c.V[1], Vec3(1, 0, 0));  // homogeneous coordinates divided by w
  auto d = off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(d.F[0].size(), 4u);
}

TEST(IoOff, TruncationSaysWhatIsMissing) {
  auto e1 = expect_error<IOError>([] { off("OFF\n4 1 0\n0 0 0\n1 0 0\n"); });
  EXPECT_TRUE(contains(e1.what(), "2 of 4 vertices")) << e1.what();
  auto e2 = expect_error<IOError>([] { off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"); });
  EXPECT_TRUE(contains(e2.what(), "1 of 2 faces")) << e2.what();
  auto e3 = expect_error<IOError>([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"); });
  EXPECT_TRUE(contains(e3.what(), "declares 4 vertices but lists 3")) << e3.what();
  auto e4 = expect_error<IOError>([] { off("OFF\n3\n"); });
  EXPECT_TRUE(contains(e4.what(), "face count")) << e4.what();
  auto e5 = expect_error<IOError>([] { off("OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n"); });
  EXPECT_TRUE(contains(e5.what(), "vertex 0")) << e5.what();
}

TEST(IoPly, ExtraElementsPropertiesAndBigEndian) {
  std::string a =
      "ply\nformat ascii 1.0\ncomment hi\nelement vertex 3\nproperty float x\nproperty float nx\n"
      "property float y\nproperty float z\nproperty list uchar float junk\nelement face 1\n"
      "property uchar flags\nproperty list uchar int vertex_index\nelement edge 1\nproperty int v1\n"
      "property int v2\nend_header\n0 9 0 0 2 1 1\n1 9 0 0 0\n0 9 1 0 1 5\n7 3 0 1 2\n0 1\n";
  auto m = ply(a);
  ASSERT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.F[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.V[2], Vec3(0, 1, 0));

  // Big endian binary, built by hand.
  std::string b = "ply\r\nformat binary_big_endian 1.0\r\nelement vertex 3\r\nproperty double x\r\n"
                  "property double y\r\nproperty double z\r\nelement face 1\r\n"
                  "property list uchar uint vertex_indices\r\nend_header\r\n";
  auto be = [&](auto v) {
    char c[sizeof v];
    std::memcpy(c, &v, sizeof v);
    std::reverse(c, c + sizeof v);
    b.append(c, sizeof v);
  };
  double pts[9] = {0, 0, 0, 1.5, 0, 0, 0, 2.25, 0};
  for (double p : pts) be(p);
  b += char(3);
  for (uint32_t i : {0u, 1u, 2u}) be(i);
  auto n = ply(b);
  EXPECT_EQ(n.V[1], Vec3(1.5, 0, 0));
  EXPECT_EQ(n.V[2], Vec3(0, 2.25, 0));
  EXPECT_EQ(n.F[0], (std::vector<int>{0, 1, 2}));
}

TEST(IoPly, TruncatedAndMalformed) {
  auto m = mixed_mesh();
  auto bin = write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = true});
  auto e = expect_error<IOError>([&] { ply(bin.substr(0, bin.size() - 7)); });
  EXPECT_TRUE(contains(e.what(), "face 6 of 7")) << e.what();
  auto asc = write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = false});
  auto e2 = expect_error<IOError>([&] { ply(asc.substr(0, asc.find("end_header"))); });
  EXPECT_TRUE(contains(e2.what(), "end_header")) << e2.what();
  auto e3 = expect_error<IOError>([] { ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"); });
  EXPECT_TRUE(contains(e3.what(), "lacks property z")) << e3.what();
  // A list count larger than the file cannot allocate anything.
  std::string huge = "ply\nformat binary_little_endian 1.0\nelement vertex 0\nelement face 1\n"
                     "property list int int vertex_indices\nend_header\n";
  int32_t cnt = 2000000000;
  huge.append(reinterpret_cast<const char*>(&cnt), 4);
  EXPECT_THROW(ply(huge), IOError);
  std::string many = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n";
  EXPECT_THROW(ply(many), IOError);
}

TEST(IoStl, AsciiBinaryDetectionAndTruncation) {
  auto m = mixed_mesh();
  auto bin = write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = true});
  // A binary STL whose 80-byte header starts with "solid" (SolidWorks does this).
  std::string sw = bin;
  std::memcpy(sw.data(), "solid part", 10);
  EXPECT_EQ(sniff_format(sw), MeshFormat::Stl);
  EXPECT_EQ(stl(sw).num_faces(), stl(bin).num_faces());
  auto e = expect_error<IOError>([&] { stl(bin.substr(0, bin.size() - 10)); });
  EXPECT_TRUE(contains(e.what(), "truncated")) << e.what();
  auto asc = write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = false});
  auto e2 = expect_error<IOError>([&] { stl(asc.substr(0, asc.rfind("endsolid"))); });
  EXPECT_TRUE(contains(e2.what(), "endsolid")) << e2.what();
  auto e3 = expect_error<IOError>([&] { stl(asc.substr(0, asc.find("endloop"))); });
  EXPECT_TRUE(contains(e3.what(), "facet 0")) << e3.what();
  // Upper case keywords and several solids in one file.
  auto two = stl("SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\nENDSOLID a\n"
                 "solid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid b\n");
  EXPECT_EQ(two.num_faces(), 2);
  EXPECT_THROW(stl("tiny"), IOError);
}

TEST(IoDraco, GarbageAndTruncation) {
  auto s = write_mesh_to_memory(mixed_mesh(), MeshFormat::Draco);
  EXPECT_THROW(read_mesh_from_memory("DRACO garbage garbage", MeshFormat::Draco), IOError);
  EXPECT_THROW(read_mesh_from_memory(s.substr(0, s.size() / 2), MeshFormat::Draco), IOError);
  EXPECT_THROW(read_mesh_from_memory("", MeshFormat::Draco), IOError);
}

namespace {
// Draco varints: 7 bits a byte, low first.
size_t skip_varint(const std::string& s, size_t pos) {
  while (static_cast<unsigned char>(s.at(pos)) & 0x80) ++pos;
  return pos + 1;
}
std::string varint(uint64_t v) {
  std::string r;
  do {
    r += static_cast<char>((v & 0x7f) | (v > 0x7f ? 0x80 : 0));
    v >>= 7;
  } while (v);
  return r;
}
}  // namespace

// libdraco reserves and fills tables for the header's face count before reading connectivity:
// a 1.2e9-face claim in a few hundred bytes made it allocate 5 GB (CI fuzz finding). The claim
// is refused first, naming the count; a claim over the caller's limit is TooLarge.
TEST(IoDraco, FaceClaimIsCheckedBeforeDecoding) {
  const std::string real = write_mesh_to_memory(mixed_mesh(), MeshFormat::Draco);
  ASSERT_EQ(real.compare(0, 5, "DRACO"), 0);
  ASSERT_EQ(real[8], 1) << "write_draco uses edgebreaker";  // header: DRACO, 2 version bytes, type, method
  // Edgebreaker after the 11-byte header: traversal type, num_encoded_vertices, num_faces.
  const size_t faces_at = skip_varint(real, 12), faces_end = skip_varint(real, faces_at);
  const std::string edgebreaker = real.substr(0, faces_at) + varint(1'200'000'000) + real.substr(faces_end);
  auto e = expect_error<IOError>([&] { read_mesh_from_memory(edgebreaker, MeshFormat::Draco); });
  EXPECT_TRUE(contains(e.what(), "claims 1200000000 faces")) << e.what();
  // Sequential method: the face count follows the header directly.
  const std::string sequential = std::string("DRACO\x02\x02\x01\x00\x00\x00", 11) + varint(900'000'000) + varint(3) +
                                 std::string(64, '\0');
  e = expect_error<IOError>([&] { read_mesh_from_memory(sequential, MeshFormat::Draco); });
  EXPECT_TRUE(contains(e.what(), "claims 900000000 faces")) << e.what();
  // Under the byte bound but over the caller's limit.
  auto big = expect_error<TooLarge>([&] { read_mesh_from_memory(real, MeshFormat::Draco, nullptr, 2); });
  EXPECT_TRUE(contains(big.what(), "over the limit of 2")) << big.what();
  EXPECT_EQ(read_mesh_from_memory(real, MeshFormat::Draco, nullptr, 15).num_faces(), 15);  // 15 triangles
}

// The byte bound leaves room for the best-compressing genuine file: a flat regular grid,
// quantized, whose positions all predict exactly.
TEST(IoDraco, HighlyCompressedGridPassesTheClaimCheck) {
  PolyMesh grid;
  const int n = 120;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) grid.V.push_back(Vec3(i, j, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int a = j * (n + 1) + i;
      grid.F.push_back({a, a + 1, a + n + 2});
      grid.F.push_back({a, a + n + 2, a + n + 1});
    }
  const std::string s = write_mesh_to_memory(grid, MeshFormat::Draco, {}, {.draco_quantization_bits = 8});
  std::cout << "grid: " << grid.num_faces() << " faces in " << s.size() << " bytes\n";
  EXPECT_EQ(read_mesh_from_memory(s, MeshFormat::Draco).num_faces(), grid.num_faces());
}

TEST(IoJson, ErrorsNameTheElement) {
  using nlohmann::json;
  auto ok = mesh_from_json(json::parse(R"({"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]})"));
  EXPECT_EQ(ok.num_faces(), 1);
  auto e1 = expect_error<InvalidInput>([] {
    mesh_from_json(json::parse(R"({"vertices": [[0,0,0],[1,0,0],[0,1,0],[1,2]], "faces": []})"));
  });
  EXPECT_EQ(e1.field(), "vertices[3]");
  EXPECT_TRUE(contains(e1.what(), "vertices[3] must be an array of 3 numbers")) << e1.what();
  auto e2 = expect_error<InvalidInput>([] {
    mesh_from_json(json::parse(R"({"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2],[0,1,2],[0,1,2],[0,1,2],[0,1,2],[0,1,2],[0,1,2],[0,1.5,2]]})"));
  });
  EXPECT_EQ(e2.field(), "faces[7][1]");
  EXPECT_TRUE(contains(e2.what(), "faces[7][1] must be an integer")) << e2.what();
  EXPECT_THROW(mesh_from_json(json::parse(R"({"vertices": []})")), InvalidInput);
  EXPECT_THROW(mesh_from_json(json::parse(R"([1,2])")), InvalidInput);
  EXPECT_THROW(mesh_from_json(json::parse(R"({"vertices": [["a",0,0]], "faces": []})")), InvalidInput);
  EXPECT_THROW(mesh_from_json(json::parse(R"({"vertices": [], "faces": [[0, 1, 99999999999]]})")), InvalidInput);
  EXPECT_THROW(read_mesh_from_memory("{\"vertices\": [", MeshFormat::Json), IOError);
}

TEST(IoFormat, ExtensionAndSniff) {
  EXPECT_EQ(format_from_extension("a/b.c/Model.OBJ"), MeshFormat::Obj);
  EXPECT_EQ(format_from_extension("x.off"), MeshFormat::Off);
  EXPECT_EQ(format_from_extension("x.Ply"), MeshFormat::Ply);
  EXPECT_EQ(format_from_extension("x.stl"), MeshFormat::Stl);
  EXPECT_EQ(format_from_extension("x.drc"), MeshFormat::Draco);
  EXPECT_EQ(format_from_extension("x.json"), MeshFormat::Json);
  EXPECT_EQ(format_from_extension("dir.obj/noext"), MeshFormat::Unknown);
  auto m = mixed_mesh();
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Obj)), MeshFormat::Obj);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Off)), MeshFormat::Off);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Ply)), MeshFormat::Ply);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = false})), MeshFormat::Stl);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Stl)), MeshFormat::Stl);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Draco)), MeshFormat::Draco);
  EXPECT_EQ(sniff_format(write_mesh_to_memory(m, MeshFormat::Json)), MeshFormat::Json);
  EXPECT_EQ(sniff_format("\x89PNG\r\n"), MeshFormat::Unknown);
  EXPECT_THROW(read_mesh_from_memory("\x89PNG\r\n", MeshFormat::Unknown), IOError);
  // Unknown → sniffed.
  expect_identical(read_mesh_from_memory(write_mesh_to_memory(m, MeshFormat::Off), MeshFormat::Unknown), m);
  EXPECT_STREQ(to_string(MeshFormat::Draco), "draco");
  // Guessed media types (octet-stream → Draco, text/plain → OBJ) yield to unmistakable content.
  auto stl_bytes = write_mesh_to_memory(m, MeshFormat::Stl);
  EXPECT_EQ(read_mesh_from_memory(stl_bytes, MeshFormat::Draco).num_faces(),
            read_mesh_from_memory(stl_bytes, MeshFormat::Stl).num_faces());
  expect_identical(read_mesh_from_memory(write_mesh_to_memory(m, MeshFormat::Ply), MeshFormat::Obj), m);
  // A declared PLY is not second-guessed.
  EXPECT_THROW(read_mesh_from_memory(write_mesh_to_memory(m, MeshFormat::Obj), MeshFormat::Ply), IOError);
}

// Mutation fuzz: flip, insert, delete and truncate bytes of valid files.
TEST(IoFuzz, ReadersNeverCrashOnMutatedInput) {
  auto m = mixed_mesh();
  std::vector<std::pair<MeshFormat, std::string>> seeds = {
      {MeshFormat::Obj, write_mesh_to_memory(m, MeshFormat::Obj)},
      {MeshFormat::Off, write_mesh_to_memory(m, MeshFormat::Off)},
      {MeshFormat::Ply, write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = false})},
      {MeshFormat::Ply, write_mesh_to_memory(m, MeshFormat::Ply, {}, {.binary = true})},
      {MeshFormat::Stl, write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = false})},
      {MeshFormat::Stl, write_mesh_to_memory(m, MeshFormat::Stl, {}, {.binary = true})},
      {MeshFormat::Draco, write_mesh_to_memory(m, MeshFormat::Draco)},
      {MeshFormat::Json, write_mesh_to_memory(m, MeshFormat::Json)}};
  std::mt19937 rng(12345);
  const char* interesting[] = {"-", "0", "9999999999", "nan", "inf", "\n", " ", "/", "#", "1e400", "-2147483648", "\xff"};
  int ok = 0, errors = 0;
  for (const auto& [fmt, seed] : seeds) {
    // DUPIN_FUZZ_ITERS raises the count for a long sanitizer run.
    const int iters = std::getenv("DUPIN_FUZZ_ITERS") ? std::atoi(std::getenv("DUPIN_FUZZ_ITERS")) : 1500;
    for (int iter = 0; iter < iters; ++iter) {
      std::string s = seed;
      int edits = 1 + rng() % 4;
      for (int k = 0; k < edits && !s.empty(); ++k) {
        size_t pos = rng() % s.size();
        switch (rng() % 5) {
          case 0: s[pos] = static_cast<char>(rng()); break;
          case 1: s.insert(pos, interesting[rng() % std::size(interesting)]); break;
          case 2: s.erase(pos, 1 + rng() % 8); break;
          case 3: s.resize(pos); break;
          default: s[pos] ^= static_cast<char>(1 << (rng() % 8)); break;
        }
      }
      for (MeshFormat f : {fmt, MeshFormat::Unknown}) {
        try {
          auto r = read_mesh_from_memory(s, f);
          try {
            validate_mesh(r);
          } catch (const Error&) {
          }
          ++ok;
        } catch (const Error&) {
          ++errors;
        }  // any other exception type fails the test (gtest reports it)
      }
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(errors, 0);
}
