// Fuzz regressions for the JSON request parser/validator and the Hops parser: saved
// crash inputs and hand-made hostile inputs replayed through the fuzz bodies (fuzz/api_bodies.h).
#include <gtest/gtest.h>

#include "../fuzz/api_bodies.h"
#include "fuzz_replay_util.h"

using dupin::fuzz_test::make;
using dupin::fuzz_test::replay;
using dupin::fuzz_test::saved_inputs;

TEST(FuzzRegressions, SavedJsonRequestInputs) { replay(saved_inputs("json_request"), dupin::fuzz::json_request); }
TEST(FuzzRegressions, SavedHopsInputs) { replay(saved_inputs("hops"), dupin::fuzz::hops); }
TEST(FuzzRegressions, SavedHopsDataInputs) { replay(saved_inputs("hops_data"), dupin::fuzz::hops_data); }

// A data string nested 100,000 deep crashed the server (stack overflow in dump).
TEST(FuzzRegressions, HostileHopsDataInputs) {
  replay({make("nested_arrays", std::string(100000, '[') + std::string(100000, ']')),
          make("nested_objects", [] {
            std::string s;
            for (int i = 0; i < 100000; ++i) s += "{\"a\":";
            return s + "1" + std::string(100000, '}');
          }()),
          make("invalid_utf8", "\"\xff\""), make("number_overflow", "1e400"), make("empty", "")},
         dupin::fuzz::hops_data);
}

TEST(FuzzRegressions, HostileJsonInputs) {
  replay({make("nested", std::string(100000, '[') + std::string(100000, ']')),
          make("invalid_utf8", "{\"mesh\": {\"vertices\": [], \"faces\": []}, \"params\": {\"method\": \"\xff\"}}"),
          make("huge_index", "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,1e300]]}"),
          make("negative_zero", "{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[-0,1,2]]}"),
          make("params_types", "{\"vertices\": [], \"faces\": [], \"params\": {\"target_faces\": [1], \"timeout_s\": {}}}"),
          make("query", "fixed_vertices=1,,99999999999\nmethod=\ntimeout_s=-1")},
         dupin::fuzz::json_request);
}

TEST(FuzzRegressions, HostileHopsInputs) {
  replay({make("values_not_array", "{\"pointer\": \"remesh\", \"values\": 5}"),
          make("tree_not_object", "{\"values\": [{\"ParamName\": \"Vertices\", \"InnerTree\": []}]}"),
          make("bad_path", "{\"values\": [{\"ParamName\": \"Faces\", \"InnerTree\": {\"{99999999999999999999}\": []}}]}"),
          make("data_nested", "{\"values\": [{\"ParamName\": \"HexSize\", \"InnerTree\": {\"{0}\": [{\"data\": \"[[[[1]]]]\"}]}}]}")},
         dupin::fuzz::hops);
}
