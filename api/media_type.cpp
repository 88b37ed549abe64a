// HTTP media types of the mesh formats (see media_type.h).
#include "media_type.h"

#include <algorithm>
#include <cctype>

namespace dupin::api {

namespace {
bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
}  // namespace

MeshFormat format_from_content_type(const std::string& ct) {
  std::string t = ct.substr(0, ct.find(';'));  // drop "; charset=..."
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  while (!t.empty() && is_ws(t.back())) t.pop_back();
  t.erase(0, std::min(t.size(), t.find_first_not_of(" \t")));
  if (t == "model/obj" || t == "text/plain" || t == "text/x-obj" || t == "application/x-tgif") return MeshFormat::Obj;
  if (t == "model/off" || t == "application/off") return MeshFormat::Off;
  if (t == "model/ply" || t == "application/ply" || t == "model/x-ply") return MeshFormat::Ply;
  if (t == "model/stl" || t == "application/sla" || t == "model/x.stl-binary" ||
      t == "model/x.stl-ascii" || t == "application/vnd.ms-pki.stl")
    return MeshFormat::Stl;
  if (t == "application/draco" || t == "model/draco" || t == "model/x-draco" ||
      t == "application/octet-stream")
    return MeshFormat::Draco;
  if (t == "application/json" || t == "text/json") return MeshFormat::Json;
  return MeshFormat::Unknown;
}

}  // namespace dupin::api
