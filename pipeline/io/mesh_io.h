// Stage 0 I/O: read OBJ/OFF/PLY/STL, Draco .drc (libdraco) and the JSON mesh
// {"vertices": [[x,y,z],...], "faces": [[i,j,k,...],...]}; write OBJ/OFF/PLY/STL/Draco/JSON.
// Readers return a raw polygon soup (no validation, no triangulation): see validate.h.
//
// OBJ, OFF, PLY and STL are parsed by our own readers, not OpenMesh's: OpenMesh builds a
// half-edge mesh while reading and silently drops every face it cannot add ("complex edge",
// "complex vertex"), which would hide exactly the defects validation must name; it also cannot
// report a bad index with its line. Our readers keep every face as written, resolve OBJ's
// relative (negative) indices, accept `v/vt/vn` corners and backslash line continuation, never
// trust a count in a header to allocate memory, and throw IOError naming the line / what is
// missing on truncated input.
// OpenMesh stays the independent reference: the tests read our files back with it (it welds
// STL corners on read; we leave that to validation's weld). Not supported: binary OFF, nOFF.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace dupin {

enum class MeshFormat { Obj, Off, Ply, Stl, Draco, Json, Unknown };
MeshFormat format_from_extension(const std::string& path);   //!< by file name suffix
MeshFormat sniff_format(const std::string& bytes);           //!< by leading bytes
const char* to_string(MeshFormat f);

//! Polygon soup as read; faces may be n-gons, indices are not checked.
using RawMesh = PolyMesh;

//! Largest face count any reader accepts (the API's ceiling for max_faces).
constexpr long long kMaxReadFaces = 100'000'000;

struct FaceAttributes;

//! Format from the extension (sniffed from the bytes when the extension is unknown); throws IOError.
RawMesh read_mesh(const std::string& path);
//! `format` Unknown → sniffed; the guessed mappings (Draco from application/octet-stream, OBJ
//! from text/plain) yield to an unmistakable signature in the bytes. Throws IOError on syntax errors and truncation (message names the
//! line or element and what is missing), InvalidInput for JSON meshes with bad elements.
//! PLY face properties "planarity" and "red/green/blue" are returned in `attr` when given.
//! A Draco body whose header claims more than `max_faces` faces throws TooLarge before libdraco
//! allocates for them (the other readers never allocate by a claim; callers check the result).
RawMesh read_mesh_from_memory(const std::string& bytes, MeshFormat format,
                              FaceAttributes* attr = nullptr, long long max_faces = kMaxReadFaces);
RawMesh mesh_from_json(const nlohmann::json& j);  //!< throws InvalidInput naming "vertices[i]" etc.

//! Per-face scalar and colour data written where the format supports it (PLY face properties).
struct FaceAttributes {
  std::vector<double> planarity;              //!< #F or empty
  std::vector<std::array<uint8_t, 3>> color;  //!< #F or empty
};

struct WriteOptions {
  bool binary = true;               //!< PLY and STL: binary little endian (else ascii)
  int draco_quantization_bits = 0;  //!< 0 = lossless float32 positions; 1..30 = quantized
};

//! OBJ, OFF, PLY and JSON keep n-gon faces and write coordinates with round-trip precision
//! (shortest decimal that reads back to the same double; binary PLY stores doubles). STL and
//! Draco are triangle-only: n-gons are ear-clipped (triangulate.h); binary STL and Draco store
//! float32 positions, ascii STL full precision.
void write_mesh(const std::string& path, const PolyMesh& m, const FaceAttributes& attr = {},
                const WriteOptions& wo = {});
std::string write_mesh_to_memory(const PolyMesh& m, MeshFormat format,
                                 const FaceAttributes& attr = {}, const WriteOptions& wo = {});
nlohmann::json mesh_to_json(const PolyMesh& m);

//! OBJ with texture coordinates per corner (for `dupin param`).
void write_obj_with_uv(const std::string& path, const TriMesh& m,
                       const std::vector<std::array<Vec2, 3>>& uv);

//! Line set (segments) as OBJ `l` elements, for direction fields.
void write_lines_obj(const std::string& path, const std::vector<std::pair<Vec3, Vec3>>& segments);
//! Polylines as OBJ: each one's points as `v` lines, then one `l` line through them in order.
void write_polylines_obj(const std::string& path, const std::vector<std::vector<Vec3>>& polylines);

}  // namespace dupin
