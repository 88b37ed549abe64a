// Fuzz bodies for stage-0 readers (OBJ/OFF/PLY/STL, Draco) and validation (issue 10).
// The bodies of the libFuzzer targets, shared with the regression tests that replay saved
// crash inputs (tests/fuzz_regressions/): each returns normally or lets a non-dupin exception
// escape (a crash for libFuzzer, a failure for the test).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include "fuzz_util.h"
#include "io/mesh_io.h"
#include "io/validate.h"

namespace dupin::fuzz {

// libFuzzer target: OBJ/OFF/PLY/STL readers (read_mesh_from_memory) and, on what they accept,
// stage-0 validation with a small face limit. First byte picks the format (or sniffing).
inline void mesh_readers(const uint8_t* data, size_t size) {
  if (size < 1) return;
  static const dupin::MeshFormat formats[] = {dupin::MeshFormat::Obj, dupin::MeshFormat::Off, dupin::MeshFormat::Ply,
                                              dupin::MeshFormat::Stl, dupin::MeshFormat::Unknown};
  const dupin::MeshFormat fmt = formats[data[0] % 5];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  expect_clean([&] {
    dupin::FaceAttributes attr;
    dupin::RawMesh m = dupin::read_mesh_from_memory(bytes, fmt, &attr);
    if (m.F.size() > 4000 || m.V.size() > 12000) return;
    dupin::ValidateOptions vo;
    vo.max_faces = 2000;
    vo.split_nonmanifold_vertices = data[0] & 8;
    dupin::validate_mesh(m, vo);
  });
  return;
}

// libFuzzer target: the Draco decoder path of read_mesh_from_memory (libdraco + our conversion).
inline void draco(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  expect_clean([&] {
    dupin::RawMesh m = dupin::read_mesh_from_memory(bytes, dupin::MeshFormat::Draco);
    if (m.F.size() > 4000) return;
    dupin::ValidateOptions vo;
    vo.max_faces = 2000;
    dupin::validate_mesh(m, vo);
  });
  return;
}

}  // namespace dupin::fuzz
