// Fuzz bodies for stage-0 readers (OBJ/OFF/PLY/STL, Draco) and validation.
// The bodies of the libFuzzer targets, shared with the regression tests that replay saved
// crash inputs (tests/fuzz_regressions/): each returns normally or lets a non-dupin exception
// escape (a crash for libFuzzer, a failure for the test).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <cstdlib>
#include <vector>

#include "fuzz_util.h"
#include "io/json_stream.h"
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

// libFuzzer target: the streaming JSON reader (io/json_stream.h). Checked against the DOM
// reader it replaces: wherever the document nests at most kMaxJsonDepth levels, read_json_mesh
// and nlohmann's DOM + mesh_from_json must both fail or give the same mesh; the request-body
// parse must respect its face and value limits.
inline void json_stream(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool streamed_ok = false, dom_ok = false;
  dupin::RawMesh streamed, dom;
  try {
    streamed = dupin::read_json_mesh(text);
    streamed_ok = true;
  } catch (const dupin::Error&) {
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_discarded()) {
    std::vector<std::pair<const nlohmann::json*, int>> stack{{&j, 1}};  // iterative depth check
    int depth = 0;
    while (!stack.empty()) {
      auto [v, d] = stack.back();
      stack.pop_back();
      if (!v->is_structured()) continue;
      depth = std::max(depth, d);
      for (const auto& c : *v) stack.emplace_back(&c, d + 1);
    }
    if (depth > dupin::kMaxJsonDepth) return;  // the streamed reader refuses it, by design
    try {
      dom = dupin::mesh_from_json(j);
      dom_ok = true;
    } catch (const dupin::Error&) {
    }
  }
  if (streamed_ok != dom_ok) std::abort();  // one reader accepts what the other refuses
  if (streamed_ok && (streamed.V != dom.V || streamed.F != dom.F)) std::abort();
  expect_clean([&] {
    dupin::StreamedJson s = dupin::parse_json_streaming(text, {.max_faces = 64, .max_dom_values = 256}, "fuzz");
    for (const dupin::StreamedMesh* m : {&s.top, &s.nested})
      if (m->mesh.F.size() > 64 || m->mesh.V.size() > 3 * 64 + 3) std::abort();
  });
}

}  // namespace dupin::fuzz
