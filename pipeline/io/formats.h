// Internal to io/: one reader and one writer per format, each in its own file (obj.cpp,
// off.cpp, ply.cpp, stl.cpp, draco.cpp); mesh_io.cpp dispatches to them by MeshFormat.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "io/mesh_io.h"

namespace dupin::io {

RawMesh read_obj(std::string_view s);
std::string write_obj(const PolyMesh& m);

RawMesh read_off(std::string_view s);
std::string write_off(const PolyMesh& m);

//! Fills `attr` (when given) with the face properties "planarity" and "red/green/blue".
RawMesh read_ply(std::string_view s, FaceAttributes* attr);
std::string write_ply(const PolyMesh& m, const FaceAttributes& attr, bool binary);

//! Triangle count in a binary STL header (bytes 80..83, little endian); `s` has >= 84 bytes.
uint32_t stl_binary_count(std::string_view s);
RawMesh read_stl(std::string_view s);
std::string write_stl(const PolyMesh& m, bool binary);

//! Throws TooLarge before decoding when the header claims more than `max_faces` faces.
RawMesh read_draco(std::string_view s, long long max_faces);
std::string write_draco(const PolyMesh& m, int quantization_bits);

//! Whole files as bytes; throw IOError naming the path and the system's reason.
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& data);

}  // namespace dupin::io
