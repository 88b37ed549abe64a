// libFuzzer target: the Draco decoder path of read_mesh_from_memory (libdraco + our conversion).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "io/mesh_io.h"
#include "io/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  dupin::fuzz::expect_clean([&] {
    dupin::RawMesh m = dupin::read_mesh_from_memory(bytes, dupin::MeshFormat::Draco);
    if (m.F.size() > 4000) return;
    dupin::ValidateOptions vo;
    vo.max_faces = 2000;
    dupin::validate_mesh(m, vo);
  });
  return 0;
}
