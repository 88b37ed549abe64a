// Stage 0 I/O: read OBJ/OFF/PLY/STL (OpenMesh), Draco .drc (libdraco) and the JSON mesh
// {"vertices": [[x,y,z],...], "faces": [[i,j,k,...],...]}; write OBJ/OFF/PLY/Draco with n-gons.
// Readers return a raw polygon soup (no validation, no triangulation): see validate.h.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace dupin {

enum class MeshFormat { Obj, Off, Ply, Stl, Draco, Json, Unknown };
MeshFormat format_from_extension(const std::string& path);   //!< by file name suffix
MeshFormat format_from_content_type(const std::string& ct);  //!< by HTTP media type
MeshFormat sniff_format(const std::string& bytes);           //!< by leading bytes
const char* to_string(MeshFormat f);

//! Polygon soup as read; faces may be n-gons, indices are not checked.
using RawMesh = PolyMesh;

RawMesh read_mesh(const std::string& path);  //!< format from the extension; throws IOError
RawMesh read_mesh_from_memory(const std::string& bytes, MeshFormat format);
RawMesh mesh_from_json(const nlohmann::json& j);  //!< throws InvalidInput naming "vertices[i]" etc.

//! Per-face scalar and colour data written where the format supports it (PLY face properties).
struct FaceAttributes {
  std::vector<double> planarity;              //!< #F or empty
  std::vector<std::array<uint8_t, 3>> color;  //!< #F or empty
};

void write_mesh(const std::string& path, const PolyMesh& m, const FaceAttributes& attr = {});
std::string write_mesh_to_memory(const PolyMesh& m, MeshFormat format, const FaceAttributes& attr = {});
nlohmann::json mesh_to_json(const PolyMesh& m);

//! OBJ with texture coordinates per corner (for `dupin param`).
void write_obj_with_uv(const std::string& path, const TriMesh& m,
                       const std::vector<std::array<Vec2, 3>>& uv);

//! Line set (segments) as OBJ `l` elements, for direction fields.
void write_lines_obj(const std::string& path, const std::vector<std::pair<Vec3, Vec3>>& segments);

}  // namespace dupin
