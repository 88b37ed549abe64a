// Fuzz regressions for the whole pipeline on small meshes: saved crash inputs replayed
// through the fuzz body (fuzz/pipeline_body.h), plus small degenerate meshes in its byte layout.
#include <gtest/gtest.h>

#include "../fuzz/pipeline_body.h"
#include "fuzz_replay_util.h"

using dupin::fuzz_test::make;
using dupin::fuzz_test::replay;
using dupin::fuzz_test::saved_inputs;

TEST(FuzzRegressions, SavedPipelineInputs) { replay(saved_inputs("pipeline"), dupin::fuzz::pipeline); }

// Layout: flags, #V-1, int8 xyz per vertex, then index triples (fuzz/pipeline_body.h).
TEST(FuzzRegressions, DegenerateSmallMeshes) {
  const std::string quad = std::string("\x00\x03", 2) + std::string("\x00\x00\x00\x10\x00\x00\x10\x10\x00\x00\x10\x00", 12);
  for (char flags : {'\x00', '\x01', '\x40', '\x81'}) {
    std::string f(1, flags);
    replay({make("two_triangles", f + quad.substr(1) + std::string("\x00\x01\x02\x00\x02\x03", 6)),
            make("same_triangle_twice", f + quad.substr(1) + std::string("\x00\x01\x02\x00\x01\x02", 6)),
            make("flipped_pair", f + quad.substr(1) + std::string("\x00\x01\x02\x00\x03\x02", 6)),
            make("collapsed", f + std::string("\x02", 1) + std::string(9, '\0') + std::string("\x00\x01\x02", 3)),
            make("fin", f + quad.substr(1) + std::string("\x00\x01\x02\x00\x01\x03\x01\x00\x03", 9))},
           dupin::fuzz::pipeline);
  }
}
