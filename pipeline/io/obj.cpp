// Stage 0 I/O, OBJ: the reader (relative indices, `v/vt/vn` corners, backslash continuation)
// and the writers for meshes, per-corner texture coordinates and line sets.
#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/emit.h"
#include "io/formats.h"
#include "io/scanner.h"

namespace dupin {
namespace io {

RawMesh read_obj(Sv s) {
  RawMesh m;
  m.V.reserve(s.size() / 40);
  m.F.reserve(s.size() / 40);
  const char* p = s.data();
  const char* const end = p + s.size();
  int line = 0, stmt_line = 0;  // errors name the statement's first line
  std::vector<int> face;
  auto fail = [&](const std::string& why) {
    throw IOError("io: obj line " + std::to_string(stmt_line) + ": " + why,
                  "line " + std::to_string(stmt_line));
  };
  std::string joined;  // a statement continued over several lines with a trailing backslash
  while (p < end) {
    stmt_line = ++line;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', end - p));
    const char* le = nl ? nl : end;
    const char* q = p;
    p = nl ? nl + 1 : end;
    auto continued = [](const char* a, const char* b) {
      while (b > a && (b[-1] == '\r' || b[-1] == ' ' || b[-1] == '\t')) --b;
      return b > a && b[-1] == '\\' ? b - 1 : nullptr;
    };
    if (const char* bs = continued(q, le)) {
      joined.assign(q, bs);
      while (p < end) {
        ++line;
        const char* nl2 = static_cast<const char*>(std::memchr(p, '\n', end - p));
        const char* le2 = nl2 ? nl2 : end;
        const char* q2 = p;
        p = nl2 ? nl2 + 1 : end;
        const char* bs2 = continued(q2, le2);
        joined += ' ';
        joined.append(q2, bs2 ? bs2 : le2);
        if (!bs2) break;
      }
      q = joined.data();
      le = q + joined.size();
    }
    while (q < le && is_space(*q)) ++q;
    if (q >= le || *q == '#') continue;
    const char* kw = q;
    while (q < le && !is_space(*q)) ++q;
    Sv key(kw, q - kw);
    if (key == "v") {
      double c[3];
      for (int k = 0; k < 3; ++k) {
        while (q < le && is_space(*q)) ++q;
        const char* r = q < le ? parse_double(q, le, c[k]) : nullptr;
        if (!r || (r < le && !is_space(*r)))
          fail("'v' needs 3 numeric coordinates, got " + quote(Sv(kw, le - kw)));
        q = r;
      }
      m.V.emplace_back(c[0], c[1], c[2]);  // optional w / vertex colours are ignored
    } else if (key == "f" || key == "fo") {
      face.clear();
      while (true) {
        while (q < le && is_space(*q)) ++q;
        if (q >= le || *q == '#') break;
        long long idx;
        const char* r = parse_int(q, le, idx);
        if (!r || (r < le && !is_space(*r) && *r != '/'))
          fail("bad face corner " + quote(Sv(q, std::find_if(q, le, is_space) - q)));
        q = r;
        while (q < le && !is_space(*q)) ++q;  // skip "/vt/vn"
        if (idx == 0) fail("face index 0 is invalid (OBJ indices start at 1)");
        long long abs_idx = idx > 0 ? idx - 1 : static_cast<long long>(m.V.size()) + idx;
        if (abs_idx < 0)
          fail("relative index " + std::to_string(idx) + " refers before the first vertex (" +
               std::to_string(m.V.size()) + " defined so far)");
        face.push_back(checked_index(abs_idx, "obj line " + std::to_string(stmt_line)));
      }
      m.F.push_back(face);  // < 3 corners: kept, validation names the face
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, p, curves...: not geometry we remesh
  }
  return m;
}

std::string write_obj(const PolyMesh& m) {
  std::string out = "# dupin mesh: " + std::to_string(m.V.size()) + " vertices, " +
                    std::to_string(m.F.size()) + " faces\n";
  out.reserve(m.V.size() * 60 + m.F.size() * 40);
  for (const auto& p : m.V) {
    out += "v ";
    put_vec(out, p);
    out += '\n';
  }
  for (const auto& f : m.F) {
    out += 'f';
    for (int v : f) {
      out += ' ';
      put_int(out, static_cast<long long>(v) + 1);
    }
    out += '\n';
  }
  return out;
}

}  // namespace io

using namespace io;

void write_obj_with_uv(const std::string& path, const TriMesh& m, const std::vector<std::array<Vec2, 3>>& uv) {
  if (uv.size() != m.F.size())
    throw IOError("io: write_obj_with_uv: " + std::to_string(uv.size()) + " uv triples for " +
                  std::to_string(m.F.size()) + " faces");
  std::string out = "# dupin parametrisation: one vt per corner\n";
  for (const auto& p : m.V) {
    out += "v ";
    put_vec(out, p);
    out += '\n';
  }
  for (const auto& t : uv)
    for (const auto& c : t) {
      out += "vt ";
      put_double(out, c.x());
      out += ' ';
      put_double(out, c.y());
      out += '\n';
    }
  for (size_t f = 0; f < m.F.size(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      put_int(out, m.F[f][k] + 1);
      out += '/';
      put_int(out, static_cast<long long>(3 * f + k + 1));
    }
    out += '\n';
  }
  write_file(path, out);
}

void write_lines_obj(const std::string& path, const std::vector<std::pair<Vec3, Vec3>>& segments) {
  std::string out = "# dupin line set: " + std::to_string(segments.size()) + " segments\n";
  for (const auto& [a, b] : segments) {
    out += "v ";
    put_vec(out, a);
    out += "\nv ";
    put_vec(out, b);
    out += '\n';
  }
  for (size_t i = 0; i < segments.size(); ++i) {
    out += "l ";
    put_int(out, static_cast<long long>(2 * i + 1));
    out += ' ';
    put_int(out, static_cast<long long>(2 * i + 2));
    out += '\n';
  }
  write_file(path, out);
}

void write_polylines_obj(const std::string& path, const std::vector<std::vector<Vec3>>& polylines) {
  std::string out = "# dupin polylines: " + std::to_string(polylines.size()) + "\n";
  for (const auto& line : polylines)
    for (const auto& p : line) {
      out += "v ";
      put_vec(out, p);
      out += '\n';
    }
  long long next = 1;
  for (const auto& line : polylines) {
    out += 'l';
    for (size_t i = 0; i < line.size(); ++i) {
      out += ' ';
      put_int(out, next++);
    }
    out += '\n';
  }
  write_file(path, out);
}

}  // namespace dupin
