// TEMPORARY placeholder so the whole pipeline links while this stage is written; replace wholesale.
#include "io/mesh_io.h"
#include <nlohmann/json.hpp>
#include "core/errors.h"
namespace dupin {
MeshFormat format_from_extension(const std::string&) { return MeshFormat::Unknown; }
MeshFormat format_from_content_type(const std::string&) { return MeshFormat::Unknown; }
MeshFormat sniff_format(const std::string&) { return MeshFormat::Unknown; }
const char* to_string(MeshFormat) { return "unknown"; }
RawMesh read_mesh(const std::string&) { throw IOError("io: not implemented yet"); }
RawMesh read_mesh_from_memory(const std::string&, MeshFormat) { throw IOError("io: not implemented yet"); }
RawMesh mesh_from_json(const nlohmann::json&) { throw IOError("io: not implemented yet"); }
void write_mesh(const std::string&, const PolyMesh&, const FaceAttributes&) { throw IOError("io: not implemented yet"); }
std::string write_mesh_to_memory(const PolyMesh&, MeshFormat, const FaceAttributes&) { throw IOError("io: not implemented yet"); }
nlohmann::json mesh_to_json(const PolyMesh&) { throw IOError("io: not implemented yet"); }
void write_obj_with_uv(const std::string&, const TriMesh&, const std::vector<std::array<Vec2, 3>>&) { throw IOError("io: not implemented yet"); }
void write_lines_obj(const std::string&, const std::vector<std::pair<Vec3, Vec3>>&) { throw IOError("io: not implemented yet"); }
}
