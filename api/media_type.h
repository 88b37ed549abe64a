// HTTP media types of the mesh formats: what a Content-Type or Accept entry names.
#pragma once
#include <string>

#include "io/mesh_io.h"

namespace dupin::api {

//! Format named by a media type, parameters and case ignored ("Model/PLY; charset=x" → Ply);
//! text/plain is OBJ, application/octet-stream Draco (guesses the reader lets a signature
//! override). Unknown for anything else.
MeshFormat format_from_content_type(const std::string& content_type);

}  // namespace dupin::api
