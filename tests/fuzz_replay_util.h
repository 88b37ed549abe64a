// Replays saved fuzzer inputs (tests/fuzz_regressions/<target>/*) through a fuzz body.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dupin::fuzz_test {

struct Input {
  std::string name, bytes;
};

inline std::vector<Input> saved_inputs(const std::string& target) {
  std::vector<Input> out;
  const std::filesystem::path dir = std::filesystem::path(DUPIN_SOURCE_DIR) / "tests" / "fuzz_regressions" / target;
  if (!std::filesystem::is_directory(dir)) return out;
  for (auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    out.push_back({e.path().filename().string(), ss.str()});
  }
  return out;
}

//! Every input must go through `body` without an exception escaping (dupin::Error is caught
//! inside the body; anything else would be a 500 over HTTP).
template <class Body>
void replay(const std::vector<Input>& inputs, Body&& body) {
  for (auto& in : inputs) {
    SCOPED_TRACE(in.name);
    EXPECT_NO_THROW(body(reinterpret_cast<const uint8_t*>(in.bytes.data()), in.bytes.size()));
  }
}

inline Input make(const std::string& name, const std::string& bytes) { return {name, bytes}; }

}  // namespace dupin::fuzz_test
