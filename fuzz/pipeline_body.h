// Fuzz body for the whole pipeline on small fuzzed meshes.
// The bodies of the libFuzzer targets, shared with the regression tests that replay saved
// crash inputs (tests/fuzz_regressions/): each returns normally or lets a non-dupin exception
// escape (a crash for libFuzzer, a failure for the test).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include "fuzz_util.h"
#include "pipeline.h"

namespace dupin::fuzz {

// libFuzzer target: the whole pipeline (run_pipeline) on small fuzzed meshes, face limit 200.
// Input layout (compact so mutations stay meshes): byte 0 = method / flags, byte 1 = #vertices
// (≤ 64), then 3 signed bytes per vertex (a coarse lattice: coincident points, collinear
// triples and flat patches are common), then triangles as 3 bytes each (indices mod #vertices,
// ≤ 200 triangles).
inline void pipeline(const uint8_t* data, size_t size) {
  if (size < 2) return;
  const int flags = data[0];
  const int nv = 1 + data[1] % 64;
  size_t p = 2;
  dupin::PolyMesh m;
  for (int i = 0; i < nv && p + 3 <= size; ++i, p += 3)
    m.V.push_back(dupin::Vec3(static_cast<int8_t>(data[p]), static_cast<int8_t>(data[p + 1]),
                              static_cast<int8_t>(data[p + 2])) / 16.0);
  if (m.V.size() < 3) return;
  for (; p + 3 <= size && m.F.size() < 200; p += 3)
    m.F.push_back({static_cast<int>(data[p] % m.V.size()), static_cast<int>(data[p + 1] % m.V.size()),
                   static_cast<int>(data[p + 2] % m.V.size())});
  if (m.F.empty()) return;
  dupin::PipelineOptions opt;
  opt.method = (flags & 1) ? dupin::Method::Tpi : dupin::Method::Dupin;
  opt.target_faces = 8 + (flags >> 1) % 40;
  opt.validate.max_faces = 200;
  opt.validate.split_nonmanifold_vertices = flags & 64;
  opt.compute_distance = flags & 128;
  expect_clean([&] { dupin::run_pipeline(m, opt); });
  return;
}

}  // namespace dupin::fuzz
