// libFuzzer target: OBJ/OFF/PLY/STL readers (read_mesh_from_memory) and, on what they accept,
// stage-0 validation with a small face limit. First byte picks the format (or sniffing).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "io/mesh_io.h"
#include "io/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const dupin::MeshFormat formats[] = {dupin::MeshFormat::Obj, dupin::MeshFormat::Off, dupin::MeshFormat::Ply,
                                              dupin::MeshFormat::Stl, dupin::MeshFormat::Unknown};
  const dupin::MeshFormat fmt = formats[data[0] % 5];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  dupin::fuzz::expect_clean([&] {
    dupin::FaceAttributes attr;
    dupin::RawMesh m = dupin::read_mesh_from_memory(bytes, fmt, &attr);
    if (m.F.size() > 4000 || m.V.size() > 12000) return;
    dupin::ValidateOptions vo;
    vo.max_faces = 2000;
    vo.split_nonmanifold_vertices = data[0] & 8;
    dupin::validate_mesh(m, vo);
  });
  return 0;
}
