// Stage 0 I/O: which format a file is, from its name or from its leading bytes.
#include <string>
#include <string_view>

#include "io/formats.h"
#include "io/mesh_io.h"
#include "io/scanner.h"

namespace dupin {

using namespace io;

MeshFormat format_from_extension(const std::string& path) {
  size_t dot = path.find_last_of('.');
  size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return MeshFormat::Unknown;
  std::string ext = lower(Sv(path).substr(dot + 1));
  if (ext == "obj") return MeshFormat::Obj;
  if (ext == "off") return MeshFormat::Off;
  if (ext == "ply") return MeshFormat::Ply;
  if (ext == "stl") return MeshFormat::Stl;
  if (ext == "drc") return MeshFormat::Draco;
  if (ext == "json") return MeshFormat::Json;
  return MeshFormat::Unknown;
}

MeshFormat sniff_format(const std::string& bytes) {
  Sv s(bytes);
  if (s.substr(0, 5) == "DRACO") return MeshFormat::Draco;
  if (s.substr(0, 3) == "ply" && s.size() > 3 && (s[3] == '\n' || s[3] == '\r')) return MeshFormat::Ply;
  if (s.size() >= 84 && 84 + 50ull * stl_binary_count(s) == s.size())
    return MeshFormat::Stl;  // binary STL, whatever its header says
  size_t i = 0;
  while (i < s.size() && is_ws(s[i])) ++i;
  Sv rest = s.substr(i);
  if (lower(rest.substr(0, 5)) == "solid") return MeshFormat::Stl;
  if (!rest.empty() && rest[0] == '{') return MeshFormat::Json;
  {
    size_t j = 0;
    while (j < rest.size() && !is_ws(rest[j])) ++j;
    Sv first = rest.substr(0, j);
    if (first.size() >= 3 && first.size() <= 6 && first.substr(first.size() - 3) == "OFF") return MeshFormat::Off;
  }
  // OBJ: the first statements are comments or OBJ keywords.
  size_t pos = 0;
  for (int lines = 0; lines < 50 && pos < s.size(); ++lines) {
    size_t nl = s.find('\n', pos);
    Sv l = s.substr(pos, nl == Sv::npos ? Sv::npos : nl - pos);
    pos = nl == Sv::npos ? s.size() : nl + 1;
    size_t a = 0;
    while (a < l.size() && is_space(l[a])) ++a;
    l = l.substr(a);
    if (l.empty() || l[0] == '#') continue;
    size_t b = 0;
    while (b < l.size() && !is_space(l[b])) ++b;
    Sv kw = l.substr(0, b);
    for (Sv k : {"v", "vt", "vn", "vp", "f", "o", "g", "s", "l", "p", "usemtl", "mtllib"})
      if (kw == k) return MeshFormat::Obj;
    return MeshFormat::Unknown;
  }
  return MeshFormat::Unknown;
}

const char* to_string(MeshFormat f) {
  switch (f) {
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Off: return "off";
    case MeshFormat::Ply: return "ply";
    case MeshFormat::Stl: return "stl";
    case MeshFormat::Draco: return "draco";
    case MeshFormat::Json: return "json";
    default: return "unknown";
  }
}

}  // namespace dupin
