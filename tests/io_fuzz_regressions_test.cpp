// Fuzz regressions for stage-0 readers and validation: saved crash inputs and
// hand-made hostile inputs replayed through the fuzz bodies (fuzz/io_bodies.h).
#include <gtest/gtest.h>

#include "../fuzz/io_bodies.h"
#include "fuzz_replay_util.h"

using dupin::fuzz_test::make;
using dupin::fuzz_test::replay;
using dupin::fuzz_test::saved_inputs;

TEST(FuzzRegressions, SavedMeshReaderInputs) { replay(saved_inputs("mesh_readers"), dupin::fuzz::mesh_readers); }
TEST(FuzzRegressions, SavedDracoInputs) { replay(saved_inputs("draco"), dupin::fuzz::draco); }
TEST(FuzzRegressions, SavedJsonStreamInputs) { replay(saved_inputs("json_stream"), dupin::fuzz::json_stream); }

// The streaming JSON reader against the DOM reader on hand-made edge cases (the body aborts on a
// disagreement).
TEST(FuzzRegressions, HostileJsonStreamInputs) {
  replay({make("nested", std::string(100000, '[') + std::string(100000, ']')),
          make("dup_members", "{\"vertices\": [[0,0,0],[1]], \"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,2]]}"),
          make("nested_in_face", "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,[1],2]]}"),
          make("object_vertex", "{\"vertices\": [{\"x\": 1}], \"faces\": []}"),
          make("vertices_object", "{\"vertices\": {\"a\": [1, 2]}, \"faces\": []}"),
          make("float_index", "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,2.0]]}"),
          make("huge_unsigned", "{\"vertices\": [[0,0,18446744073709551615]], \"faces\": [[0,0,18446744073709551615]]}"),
          make("negative_index", "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[-1,1,2]]}"),
          make("mesh_member", "{\"mesh\": {\"vertices\": [[0,0,0]], \"faces\": [[0]]}, \"vertices\": [], \"faces\": []}"),
          make("top_array", "[[0,0,0]]"), make("overflow", "{\"vertices\": [[1e400,0,0]], \"faces\": []}")},
         dupin::fuzz::json_stream);
}

// Count claims, truncation and odd numbers, each with the format byte of the fuzz body
// (0 OBJ, 1 OFF, 2 PLY, 3 STL, 4 sniff).
TEST(FuzzRegressions, HostileReaderInputs) {
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  std::string stl_claim(80, ' ');
  stl_claim += std::string("\x80\x96\x98\x00", 4);  // 10M triangles, no body
  replay({make("off_10M", std::string(1, 1) + "OFF\n3 10000000 0\n" + tri + "3 0 1 2\n"),
          make("off_negative_counts", std::string(1, 1) + "OFF\n-3 -1 0\n"),
          make("off_huge_polygon_claim", std::string(1, 1) + "OFF\n3 1 0\n" + tri + "2000000000 0 1 2\n"),
          make("ply_4G_vertices", std::string(1, 2) + "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                                  "property float x\nproperty float y\nproperty float z\nend_header\n"),
          make("ply_list_uint_count", std::string(1, 2) + "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                                      "property list uint int vertex_indices\nend_header\n" + std::string(36, '\0') +
                                      std::string("\xff\xff\xff\xff", 4)),
          make("ply_propertyless_element_1e13", std::string(1, 2) + "ply\nformat ascii 1.0\nelement junk 10000000000000\n"
                                                "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n"),
          make("stl_10M", std::string(1, 3) + stl_claim),
          make("obj_relative_overflow", std::string(1, 0) + "v 0 0 0\nf -9223372036854775808 1 1\n"),
          make("obj_nan_inf", std::string(1, 0) + "v nan inf -inf\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n"),
          make("sniff_empty", std::string(1, 4)),
          make("empty", "")},
         dupin::fuzz::mesh_readers);
}
