// Stage 0 I/O (design table, stage 0): robust readers and round-trip writers for OBJ, OFF, PLY,
// STL, Draco and the JSON mesh. See mesh_io.h for why OBJ/OFF/PLY/STL do not go through OpenMesh.
#include "io/mesh_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include <draco/compression/config/compression_shared.h>
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/compression/point_cloud/point_cloud_decoder.h>
#include <draco/core/varint_decoding.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>
#include <draco/metadata/metadata_decoder.h>

#include "core/errors.h"
#include "io/json_stream.h"
#include "io/triangulate.h"

namespace dupin {

namespace {

using Sv = std::string_view;

std::string lower(Sv s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

uint32_t bswap32(uint32_t v) { return __builtin_bswap32(v); }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_ws(char c) { return is_space(c) || c == '\n'; }

// Parses a double at p (optional '+', "nan"/"inf" accepted so validation can name them).
// Returns the end or nullptr. Values beyond double range become ±inf, underflow becomes 0.
const char* parse_double(const char* p, const char* e, double& v) {
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec == std::errc::result_out_of_range) {
    std::string tmp(p, r.ptr);
    v = std::strtod(tmp.c_str(), nullptr);  // gives ±HUGE_VAL or the denormal / 0
    return r.ptr;
  }
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

const char* parse_int(const char* p, const char* e, long long& v) {
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

std::string quote(Sv s) {
  std::string r = "'";
  for (char c : s.substr(0, 40)) r += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) r += "...";
  return r + "'";
}

// Whitespace-separated token stream with '#' comments (OFF, ascii PLY body, ascii STL).
struct Tokens {
  const char* p;
  const char* e;
  int line = 1;
  bool hash_comments = true;

  void skip() {
    while (p < e) {
      if (*p == '\n') {
        ++line;
        ++p;
      } else if (is_space(*p)) {
        ++p;
      } else if (hash_comments && *p == '#') {
        while (p < e && *p != '\n') ++p;
      } else {
        break;
      }
    }
  }
  bool at_end() {
    skip();
    return p >= e;
  }
  Sv token() {
    skip();
    const char* s = p;
    while (p < e && !is_ws(*p)) ++p;
    return Sv(s, p - s);
  }
  bool number(double& v) {
    skip();
    const char* q = parse_double(p, e, v);
    if (!q || (q < e && !is_ws(*q))) return false;
    p = q;
    return true;
  }
  bool integer(long long& v) {
    skip();
    const char* q = parse_int(p, e, v);
    if (!q || (q < e && !is_ws(*q))) return false;
    p = q;
    return true;
  }
  // Rest of the current line (for line-oriented records), advancing past its newline.
  Sv rest_of_line() {
    const char* s = p;
    while (p < e && *p != '\n') ++p;
    Sv r(s, p - s);
    if (p < e) {
      ++p;
      ++line;
    }
    return r;
  }
};

// Never trust a count from a header for allocation: cap it by what the bytes could hold.
size_t safe_reserve(long long declared, size_t bytes, size_t min_bytes_per_item) {
  if (declared <= 0) return 0;
  return static_cast<size_t>(std::min<long long>(declared, bytes / min_bytes_per_item + 1));
}

int checked_index(long long v, const std::string& what) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw IOError("io: " + what + ": vertex index " + std::to_string(v) + " does not fit in 32 bits");
  return static_cast<int>(v);
}

// ---------------------------------------------------------------------------------------- OBJ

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

// ---------------------------------------------------------------------------------------- OFF

RawMesh read_off(Sv s) {
  Tokens t{s.data(), s.data() + s.size()};
  Sv head = t.token();
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF")
    throw IOError("io: off: file does not start with an OFF header (got " + quote(head) + ")");
  Sv prefix = head.substr(0, head.size() - 3);
  if (prefix.find('n') != Sv::npos)
    throw IOError("io: off: nOFF (arbitrary dimension) is not supported");
  const int dims = prefix.find('4') != Sv::npos ? 4 : 3;
  // "OFF BINARY" is possible on the header line.
  {
    Tokens look = t;
    look.skip();
    if (look.line == t.line && look.token() == "BINARY")
      throw IOError("io: off: binary OFF is not supported");
  }
  long long nv, nf, ne;
  if (!t.integer(nv)) throw IOError("io: off: missing vertex count after the header", "line " + std::to_string(t.line));
  if (!t.integer(nf)) throw IOError("io: off: missing face count after the header", "line " + std::to_string(t.line));
  if (!t.integer(ne)) throw IOError("io: off: missing edge count after the header", "line " + std::to_string(t.line));
  if (nv < 0 || nf < 0 || nv > std::numeric_limits<int>::max() || nf > std::numeric_limits<int>::max())
    throw IOError("io: off: bad counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces");
  t.rest_of_line();
  RawMesh m;
  m.V.reserve(safe_reserve(nv, s.size(), 6));
  m.F.reserve(safe_reserve(nf, s.size(), 8));
  for (long long i = 0; i < nv; ++i) {
    if (t.at_end())
      throw IOError("io: off: file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                    " vertices (truncated)");
    int line = t.line;
    double c[4] = {0, 0, 0, 1};
    for (int k = 0; k < dims; ++k) {
      Tokens l = t;
      l.skip();
      if (l.line != line || !t.number(c[k]))
        throw IOError("io: off line " + std::to_string(line) + ": vertex " + std::to_string(i) +
                          " needs " + std::to_string(dims) + " numeric coordinates",
                      "line " + std::to_string(line));
    }
    if (dims == 4 && c[3] != 0 && std::isfinite(c[3])) {
      c[0] /= c[3];
      c[1] /= c[3];
      c[2] /= c[3];
    }
    m.V.emplace_back(c[0], c[1], c[2]);
    if (t.line == line) t.rest_of_line();  // normals, colours, texture coordinates
  }
  for (long long f = 0; f < nf; ++f) {
    if (t.at_end())
      throw IOError("io: off: file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                    " faces (truncated)");
    int line = t.line;
    long long n;
    if (!t.integer(n) || n < 0)
      throw IOError("io: off line " + std::to_string(line) + ": face " + std::to_string(f) +
                        " must start with its vertex count",
                    "line " + std::to_string(line));
    std::vector<int> face;
    face.reserve(std::min<long long>(n, 64));
    for (long long k = 0; k < n; ++k) {
      Tokens l = t;
      l.skip();
      long long idx;
      if (l.line != line || l.p >= l.e || !t.integer(idx))
        throw IOError("io: off line " + std::to_string(line) + ": face " + std::to_string(f) +
                          " declares " + std::to_string(n) + " vertices but lists " +
                          std::to_string(k),
                      "line " + std::to_string(line));
      face.push_back(checked_index(idx, "off line " + std::to_string(line)));
    }
    m.F.push_back(std::move(face));
    if (t.line == line) t.rest_of_line();  // face colour
  }
  return m;
}

// ---------------------------------------------------------------------------------------- PLY

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64, Bad };

PlyType ply_type(Sv s) {
  if (s == "char" || s == "int8") return PlyType::I8;
  if (s == "uchar" || s == "uint8") return PlyType::U8;
  if (s == "short" || s == "int16") return PlyType::I16;
  if (s == "ushort" || s == "uint16") return PlyType::U16;
  if (s == "int" || s == "int32") return PlyType::I32;
  if (s == "uint" || s == "uint32") return PlyType::U32;
  if (s == "float" || s == "float32") return PlyType::F32;
  if (s == "double" || s == "float64") return PlyType::F64;
  return PlyType::Bad;
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    default: return 0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Bad;
  bool is_list = false;
  PlyType count_type = PlyType::Bad;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

// Reads binary PLY scalars with either byte order.
struct PlyBinary {
  const unsigned char* p;
  const unsigned char* e;
  bool swap;
  bool read(PlyType t, double& out) {
    int n = ply_size(t);
    if (e - p < n) return false;
    unsigned char b[8];
    std::memcpy(b, p, n);
    if (swap) std::reverse(b, b + n);
    p += n;
    switch (t) {
      case PlyType::I8: { int8_t v; std::memcpy(&v, b, 1); out = v; break; }
      case PlyType::U8: { uint8_t v; std::memcpy(&v, b, 1); out = v; break; }
      case PlyType::I16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::U16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::I32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::U32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::F32: { float v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::F64: { double v; std::memcpy(&v, b, 8); out = v; break; }
      default: return false;
    }
    return true;
  }
};

RawMesh read_ply(Sv s, FaceAttributes* attr) {
  // Header: line based, always ascii.
  size_t pos = 0;
  int line = 0;
  auto next_line = [&](Sv& out) {
    if (pos >= s.size()) return false;
    size_t nl = s.find('\n', pos);
    size_t le = nl == Sv::npos ? s.size() : nl;
    out = s.substr(pos, le - pos);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    pos = nl == Sv::npos ? s.size() : nl + 1;
    ++line;
    return true;
  };
  auto words = [](Sv l) {
    std::vector<Sv> w;
    size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && is_space(l[i])) ++i;
      size_t j = i;
      while (j < l.size() && !is_space(l[j])) ++j;
      if (j > i) w.push_back(l.substr(i, j - i));
      i = j;
    }
    return w;
  };
  auto herr = [&](const std::string& why) {
    return IOError("io: ply header line " + std::to_string(line) + ": " + why, "line " + std::to_string(line));
  };
  Sv l;
  if (!next_line(l) || words(l).empty() || words(l)[0] != "ply") throw IOError("io: ply: file does not start with 'ply'");
  int format = -1;  // 0 ascii, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elems;
  bool ended = false;
  while (next_line(l)) {
    auto w = words(l);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (w.size() < 2) throw herr("'format' needs a value");
      if (w[1] == "ascii") format = 0;
      else if (w[1] == "binary_little_endian") format = 1;
      else if (w[1] == "binary_big_endian") format = 2;
      else throw herr("unknown format " + quote(w[1]));
    } else if (w[0] == "element") {
      long long n;
      if (w.size() < 3 || !parse_int(w[2].data(), w[2].data() + w[2].size(), n) || n < 0)
        throw herr("'element' needs a name and a non-negative count");
      elems.push_back({std::string(w[1]), n, {}});
    } else if (w[0] == "property") {
      if (elems.empty()) throw herr("'property' before any 'element'");
      PlyProperty pr;
      if (w.size() >= 5 && w[1] == "list") {
        pr.is_list = true;
        pr.count_type = ply_type(w[2]);
        pr.type = ply_type(w[3]);
        pr.name = w[4];
        if (pr.count_type == PlyType::Bad || pr.type == PlyType::Bad ||
            pr.count_type == PlyType::F32 || pr.count_type == PlyType::F64)
          throw herr("bad list property types");
      } else if (w.size() >= 3 && w[1] != "list") {
        pr.type = ply_type(w[1]);
        pr.name = w[2];
        if (pr.type == PlyType::Bad) throw herr("unknown property type " + quote(w[1]));
      } else {
        throw herr("malformed 'property' line");
      }
      elems.back().props.push_back(pr);
    } else {
      throw herr("unknown keyword " + quote(w[0]));
    }
  }
  if (!ended) throw IOError("io: ply: file ends inside the header (missing 'end_header')");
  if (format < 0) throw IOError("io: ply: header has no 'format' line");

  RawMesh m;
  const size_t body = s.size() - pos;
  const bool swap = (format == 1) != (std::endian::native == std::endian::little);
  Tokens t{s.data() + pos, s.data() + s.size()};
  t.hash_comments = false;
  t.line = line + 1;
  PlyBinary b{reinterpret_cast<const unsigned char*>(s.data() + pos),
              reinterpret_cast<const unsigned char*>(s.data() + s.size()), swap};
  auto read_value = [&](PlyType type, double& v) { return format == 0 ? t.number(v) : b.read(type, v); };

  for (const auto& el : elems) {
    const bool is_vertex = el.name == "vertex", is_face = el.name == "face";
    int ix = -1, iy = -1, iz = -1, ifc = -1, iplan = -1, ir = -1, ig = -1, ib = -1;
    for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
      const auto& n = el.props[k].name;
      bool list = el.props[k].is_list;
      if (is_vertex && !list && n == "x") ix = k;
      if (is_vertex && !list && n == "y") iy = k;
      if (is_vertex && !list && n == "z") iz = k;
      if (is_face && list && (n == "vertex_indices" || n == "vertex_index")) ifc = k;
      if (is_face && !list && n == "planarity") iplan = k;
      if (is_face && !list && n == "red") ir = k;
      if (is_face && !list && n == "green") ig = k;
      if (is_face && !list && n == "blue") ib = k;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0))
      throw IOError("io: ply: element 'vertex' lacks property " +
                    std::string(ix < 0 ? "x" : iy < 0 ? "y" : "z"));
    if (is_face && ifc < 0) throw IOError("io: ply: element 'face' lacks a 'vertex_indices' list");
    // An element without properties occupies no bytes: nothing to read, however large its count
    // (looping over a claimed 10^13 of them would hang the reader).
    if (el.props.empty()) continue;
    if (is_vertex) m.V.reserve(safe_reserve(el.count, body, 3));
    if (is_face) m.F.reserve(safe_reserve(el.count, body, 4));
    const bool want_plan = attr && iplan >= 0, want_col = attr && ir >= 0 && ig >= 0 && ib >= 0;
    for (long long i = 0; i < el.count; ++i) {
      auto truncated = [&]() {
        return IOError("io: ply: file ends in " + el.name + " " + std::to_string(i) + " of " +
                       std::to_string(el.count) + " (truncated or malformed body" +
                       (format == 0 ? ", line " + std::to_string(t.line) : std::string()) + ")");
      };
      Vec3 pnt = Vec3::Zero();
      std::vector<int> face;
      double plan = 0, rgb[3] = {0, 0, 0};
      for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
        const auto& pr = el.props[k];
        double v;
        if (pr.is_list) {
          if (!read_value(pr.count_type, v)) throw truncated();
          // A list cannot be longer than the bytes left (also keeps the cast below defined).
          if (!(v >= 0) || v != std::floor(v) || v > static_cast<double>(s.size())) throw truncated();
          long long n = static_cast<long long>(v);
          // A list longer than the remaining bytes cannot be genuine: stop before allocating.
          if (format != 0 && n * ply_size(pr.type) > b.e - b.p) throw truncated();
          if (k == ifc) face.reserve(std::min<long long>(n, 64));
          for (long long j = 0; j < n; ++j) {
            if (!read_value(pr.type, v)) throw truncated();
            if (k == ifc) {
              if (v != std::floor(v) || !(std::abs(v) < 9e18)) throw truncated();
              face.push_back(checked_index(static_cast<long long>(v), "ply face " + std::to_string(i)));
            }
          }
        } else {
          if (!read_value(pr.type, v)) throw truncated();
          if (k == ix) pnt.x() = v;
          else if (k == iy) pnt.y() = v;
          else if (k == iz) pnt.z() = v;
          else if (k == iplan) plan = v;
          else if (k == ir) rgb[0] = v;
          else if (k == ig) rgb[1] = v;
          else if (k == ib) rgb[2] = v;
        }
      }
      if (is_vertex) m.V.push_back(pnt);
      if (is_face) {
        m.F.push_back(std::move(face));
        if (want_plan) attr->planarity.push_back(plan);
        if (want_col) {
          std::array<uint8_t, 3> c;
          for (int q = 0; q < 3; ++q) c[q] = rgb[q] >= 0 ? static_cast<uint8_t>(std::min(rgb[q], 255.0)) : 0;
          attr->color.push_back(c);
        }
      }
    }
  }
  return m;
}

// ---------------------------------------------------------------------------------------- STL

bool stl_is_binary(Sv s) {
  if (s.size() < 84) return false;
  uint32_t n;
  std::memcpy(&n, s.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = bswap32(n);
  if (84 + 50ull * n == s.size()) return true;  // exact size: binary even if it starts with "solid"
  size_t i = 0;
  while (i < s.size() && is_ws(s[i])) ++i;
  return lower(s.substr(i, 5)) != "solid";
}

RawMesh read_stl(Sv s) {
  RawMesh m;
  if (stl_is_binary(s)) {
    uint32_t n;
    std::memcpy(&n, s.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = bswap32(n);
    if (84 + 50ull * n > s.size())
      throw IOError("io: stl: binary header declares " + std::to_string(n) + " triangles (" +
                    std::to_string(84 + 50ull * n) + " bytes) but the file has " +
                    std::to_string(s.size()) + " bytes (truncated)");
    m.V.reserve(3ull * n);
    m.F.reserve(n);
    const char* p = s.data() + 84;
    for (uint32_t f = 0; f < n; ++f, p += 50) {
      for (int k = 0; k < 3; ++k) {
        float c[3];
        std::memcpy(c, p + 12 + 12 * k, 12);
        if constexpr (std::endian::native == std::endian::big)
          for (float& x : c) x = std::bit_cast<float>(bswap32(std::bit_cast<uint32_t>(x)));
        m.V.emplace_back(c[0], c[1], c[2]);
      }
      int v0 = static_cast<int>(m.V.size()) - 3;
      m.F.push_back({v0, v0 + 1, v0 + 2});  // unshared corners: validation welds them
    }
    return m;
  }
  size_t first = 0;
  while (first < s.size() && is_ws(s[first])) ++first;
  if (s.size() < 84 && lower(s.substr(first, 5)) != "solid")
    throw IOError("io: stl: " + std::to_string(s.size()) +
                  " bytes is too short for a binary STL (84-byte header)");
  Tokens t{s.data(), s.data() + s.size()};
  t.hash_comments = false;
  auto expect = [&](Sv word, const std::string& where) {
    Sv w = t.token();
    if (w.empty())
      throw IOError("io: stl: file ends " + where + " (expected '" + std::string(word) + "', truncated)");
    if (lower(w) != word)
      throw IOError("io: stl line " + std::to_string(t.line) + ": expected '" + std::string(word) +
                        "' " + where + ", got " + quote(w),
                    "line " + std::to_string(t.line));
  };
  int facets = 0;
  bool any_solid = false;
  while (!t.at_end()) {
    expect("solid", "at the start of a solid");
    any_solid = true;
    t.rest_of_line();  // solid name
    while (true) {
      Sv w = t.token();
      std::string where = "in facet " + std::to_string(facets);
      if (w.empty())
        throw IOError("io: stl: file ends without 'endsolid' after " + std::to_string(facets) +
                      " facets (truncated)");
      std::string lw = lower(w);
      if (lw == "endsolid") {
        t.rest_of_line();
        break;
      }
      if (lw != "facet")
        throw IOError("io: stl line " + std::to_string(t.line) + ": expected 'facet' or 'endsolid', got " + quote(w),
                      "line " + std::to_string(t.line));
      expect("normal", where);
      double d;
      for (int k = 0; k < 3; ++k)
        if (!t.number(d)) throw IOError("io: stl line " + std::to_string(t.line) + ": bad normal " + where);
      expect("outer", where);
      expect("loop", where);
      std::vector<int> face;
      while (true) {
        Sv v = t.token();
        if (v.empty()) throw IOError("io: stl: file ends " + where + " (expected 'vertex' or 'endloop', truncated)");
        std::string lv = lower(v);
        if (lv == "endloop") break;
        if (lv != "vertex")
          throw IOError("io: stl line " + std::to_string(t.line) + ": expected 'vertex' " + where + ", got " + quote(v),
                        "line " + std::to_string(t.line));
        double c[3];
        for (int k = 0; k < 3; ++k)
          if (!t.number(c[k]))
            throw IOError("io: stl line " + std::to_string(t.line) + ": vertex " + where + " needs 3 numbers",
                          "line " + std::to_string(t.line));
        face.push_back(static_cast<int>(m.V.size()));
        m.V.emplace_back(c[0], c[1], c[2]);
      }
      expect("endfacet", where);
      m.F.push_back(std::move(face));
      ++facets;
    }
  }
  if (!any_solid) throw IOError("io: stl: empty file");
  return m;
}

// -------------------------------------------------------------------------------------- Draco

// libdraco sizes its tables from the face count in the connectivity header before it reads any
// connectivity (edgebreaker reserves and fills 3 x num_faces corners): a 30-byte body claiming
// 1.2e9 faces made it allocate 5 GB (found by CI's fuzz run). The count is read here first, the
// way Draco 1.5 reads it, and refused when over `max_faces` or more than the bytes could hold.
// Edgebreaker needs about 2 bits a face and a regular grid's positions predict to almost nothing,
// so 64 faces a byte leaves a margin over any genuine file.
constexpr long long kDracoMaxFacesPerByte = 64;

void check_draco_face_claim(Sv s, long long max_faces) {
  draco::DecoderBuffer b;
  b.Init(s.data(), s.size());
  draco::DracoHeader h;
  if (!draco::PointCloudDecoder::DecodeHeader(&b, &h).ok() || h.encoder_type != draco::TRIANGULAR_MESH)
    return;  // the decoder itself names what is wrong
  const uint16_t version = DRACO_BITSTREAM_VERSION(h.version_major, h.version_minor);
  b.set_bitstream_version(version);
  if (version >= DRACO_BITSTREAM_VERSION(1, 3) && (h.flags & METADATA_FLAG_MASK)) {
    draco::GeometryMetadata metadata;
    if (!draco::MetadataDecoder().DecodeGeometryMetadata(&b, &metadata)) return;
  }
  // Counts are varints from bitstream 2.0 on (2.2 for the sequential method), uint32 before.
  auto read_count = [&](uint16_t varint_from, uint32_t& v) {
    return version < varint_from ? b.Decode(&v) : draco::DecodeVarint(&v, &b);
  };
  uint32_t faces = 0, ignored = 0;
  if (h.encoder_method == draco::MESH_SEQUENTIAL_ENCODING) {
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 2), faces)) return;
  } else if (h.encoder_method == draco::MESH_EDGEBREAKER_ENCODING) {
    uint8_t traversal;
    if (!b.Decode(&traversal)) return;
    if (version < DRACO_BITSTREAM_VERSION(2, 2) && !read_count(DRACO_BITSTREAM_VERSION(2, 0), ignored))
      return;  // num_new_vertices
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 0), ignored)) return;  // num_encoded_vertices
    if (!read_count(DRACO_BITSTREAM_VERSION(2, 0), faces)) return;
  } else {
    return;
  }
  if (static_cast<long long>(faces) > kDracoMaxFacesPerByte * static_cast<long long>(s.size()) + 1024)
    throw IOError("io: draco: the header claims " + std::to_string(faces) + " faces, more than " +
                  std::to_string(s.size()) + " bytes can encode (corrupt or truncated)");
  if (faces > max_faces)
    throw TooLarge("io: draco: the mesh claims " + std::to_string(faces) + " faces, over the limit of " +
                       std::to_string(max_faces), "body");
}

RawMesh read_draco(Sv s, long long max_faces) {
  check_draco_face_claim(s, max_faces);
  draco::DecoderBuffer buf;
  buf.Init(s.data(), s.size());
  auto type = draco::Decoder::GetEncodedGeometryType(&buf);
  if (!type.ok()) throw IOError("io: draco: " + type.status().error_msg_string());
  if (type.value() != draco::TRIANGULAR_MESH)
    throw IOError("io: draco: the buffer holds a point cloud, not a triangle mesh");
  draco::Decoder dec;
  auto res = dec.DecodeMeshFromBuffer(&buf);
  if (!res.ok()) throw IOError("io: draco: " + res.status().error_msg_string());
  const draco::Mesh& dm = *res.value();
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos || pos->num_components() < 3) throw IOError("io: draco: mesh has no 3D POSITION attribute");
  RawMesh m;
  // Vertices are the distinct position values; points (corners with other attributes) map onto them.
  // Decoded positions are float (quantized ones are dequantized by the decoder). GetValue
  // bounds-checks against the buffer, unlike ConvertValue on a corrupt attribute.
  const auto dt = pos->data_type();
  if (dt != draco::DT_FLOAT32 && dt != draco::DT_FLOAT64)
    throw IOError("io: draco: POSITION attribute must be float32 or float64");
  m.V.resize(pos->size());
  for (uint32_t i = 0; i < pos->size(); ++i) {
    bool ok;
    if (dt == draco::DT_FLOAT32) {
      std::array<float, 3> c{};  // zeroed: copied into m.V[i] before `ok` is checked
      ok = pos->GetValue<float, 3>(draco::AttributeValueIndex(i), &c);
      m.V[i] = Vec3(c[0], c[1], c[2]);
    } else {
      std::array<double, 3> c{};
      ok = pos->GetValue<double, 3>(draco::AttributeValueIndex(i), &c);
      m.V[i] = Vec3(c[0], c[1], c[2]);
    }
    if (!ok) throw IOError("io: draco: position " + std::to_string(i) + " lies outside the attribute buffer");
  }
  m.F.resize(dm.num_faces());
  for (uint32_t f = 0; f < dm.num_faces(); ++f) {
    const auto& face = dm.face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k)
      if (face[k].value() >= dm.num_points())
        throw IOError("io: draco: face " + std::to_string(f) + " refers to point " +
                      std::to_string(face[k].value()) + " of " + std::to_string(dm.num_points()));
    m.F[f] = {static_cast<int>(pos->mapped_index(face[0]).value()),
              static_cast<int>(pos->mapped_index(face[1]).value()),
              static_cast<int>(pos->mapped_index(face[2]).value())};
  }
  return m;
}

std::string write_draco(const PolyMesh& m, int bits) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(m.F.size());
  for (const auto& f : m.F) triangulate_polygon(m.V, f.data(), static_cast<int>(f.size()), tris);
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(m.V.size()));
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  int att = dm.AddAttribute(ga, true, static_cast<uint32_t>(m.V.size()));
  for (size_t i = 0; i < m.V.size(); ++i) {
    float c[3] = {static_cast<float>(m.V[i].x()), static_cast<float>(m.V[i].y()), static_cast<float>(m.V[i].z())};
    dm.attribute(att)->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), c);
  }
  for (const auto& t : tris)
    dm.AddFace({draco::PointIndex(t[0]), draco::PointIndex(t[1]), draco::PointIndex(t[2])});
  draco::Encoder enc;
  if (bits > 0) enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, std::min(bits, 30));
  draco::EncoderBuffer out;
  auto st = enc.EncodeMeshToBuffer(dm, &out);
  if (!st.ok()) throw IOError("io: draco: encoding failed: " + st.error_msg_string());
  return std::string(out.data(), out.size());
}

// ------------------------------------------------------------------------------------ writers

void put_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip representation
  out.append(buf, r.ptr);
}
void put_int(std::string& out, long long v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void put_vec(std::string& out, const Vec3& p) {
  put_double(out, p.x());
  out += ' ';
  put_double(out, p.y());
  out += ' ';
  put_double(out, p.z());
}
template <class T>
void put_bin(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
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

std::string write_off(const PolyMesh& m) {
  std::string out = "OFF\n" + std::to_string(m.V.size()) + " " + std::to_string(m.F.size()) + " 0\n";
  out.reserve(m.V.size() * 60 + m.F.size() * 40);
  for (const auto& p : m.V) {
    put_vec(out, p);
    out += '\n';
  }
  for (const auto& f : m.F) {
    put_int(out, static_cast<long long>(f.size()));
    for (int v : f) {
      out += ' ';
      put_int(out, v);
    }
    out += '\n';
  }
  return out;
}

std::string write_ply(const PolyMesh& m, const FaceAttributes& attr, bool binary) {
  const bool plan = !attr.planarity.empty(), col = !attr.color.empty();
  if (plan && attr.planarity.size() != m.F.size())
    throw IOError("io: ply: " + std::to_string(attr.planarity.size()) + " planarity values for " +
                  std::to_string(m.F.size()) + " faces");
  if (col && attr.color.size() != m.F.size())
    throw IOError("io: ply: " + std::to_string(attr.color.size()) + " colours for " +
                  std::to_string(m.F.size()) + " faces");
  size_t maxdeg = 0;
  for (const auto& f : m.F) maxdeg = std::max(maxdeg, f.size());
  const bool wide = maxdeg > 255;  // a uchar list count caps faces at 255 corners
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment dupin\nelement vertex " + std::to_string(m.V.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
         std::to_string(m.F.size()) + "\nproperty list " + (wide ? "int" : "uchar") + " int vertex_indices\n";
  if (plan) out += "property float planarity\n";
  if (col) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "end_header\n";
  if (binary) {
    out.reserve(out.size() + m.V.size() * 24 + m.F.size() * 30);
    for (const auto& p : m.V) {
      put_bin(out, p.x());
      put_bin(out, p.y());
      put_bin(out, p.z());
    }
    for (size_t f = 0; f < m.F.size(); ++f) {
      if (wide) put_bin(out, static_cast<int32_t>(m.F[f].size()));
      else put_bin(out, static_cast<uint8_t>(m.F[f].size()));
      for (int v : m.F[f]) put_bin(out, static_cast<int32_t>(v));
      if (plan) put_bin(out, static_cast<float>(attr.planarity[f]));
      if (col) for (int k = 0; k < 3; ++k) put_bin(out, attr.color[f][k]);
    }
  } else {
    for (const auto& p : m.V) {
      put_vec(out, p);
      out += '\n';
    }
    for (size_t f = 0; f < m.F.size(); ++f) {
      put_int(out, static_cast<long long>(m.F[f].size()));
      for (int v : m.F[f]) {
        out += ' ';
        put_int(out, v);
      }
      if (plan) {
        out += ' ';
        put_double(out, static_cast<float>(attr.planarity[f]));
      }
      if (col)
        for (int k = 0; k < 3; ++k) {
          out += ' ';
          put_int(out, attr.color[f][k]);
        }
      out += '\n';
    }
  }
  return out;
}

std::string write_stl(const PolyMesh& m, bool binary) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(m.F.size());
  for (const auto& f : m.F) triangulate_polygon(m.V, f.data(), static_cast<int>(f.size()), tris);
  auto normal = [&](const std::array<int, 3>& t) {
    Vec3 n = (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]);
    double l = n.norm();
    return l > 0 ? Vec3(n / l) : Vec3::Zero();
  };
  std::string out;
  if (binary) {
    out.assign(80, ' ');
    out.replace(0, 17, "dupin binary STL ");
    put_bin(out, static_cast<uint32_t>(tris.size()));
    out.reserve(84 + 50 * tris.size());
    for (const auto& t : tris) {
      Vec3 n = normal(t);
      for (int k = 0; k < 3; ++k) put_bin(out, static_cast<float>(n[k]));
      for (int v : t)
        for (int k = 0; k < 3; ++k) put_bin(out, static_cast<float>(m.V[v][k]));
      put_bin(out, static_cast<uint16_t>(0));
    }
  } else {
    out = "solid dupin\n";
    for (const auto& t : tris) {
      out += " facet normal ";
      put_vec(out, normal(t));
      out += "\n  outer loop\n";
      for (int v : t) {
        out += "   vertex ";
        put_vec(out, m.V[v]);
        out += '\n';
      }
      out += "  endloop\n endfacet\n";
    }
    out += "endsolid dupin\n";
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError("io: cannot open '" + path + "' for reading: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IOError("io: error reading '" + path + "'");
  return std::move(ss).str();
}

void write_file(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IOError("io: cannot open '" + path + "' for writing: " + std::strerror(errno));
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) throw IOError("io: error writing '" + path + "'");
}

}  // namespace

// ------------------------------------------------------------------------------------- public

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

MeshFormat format_from_content_type(const std::string& ct) {
  std::string t = lower(Sv(ct).substr(0, ct.find(';')));  // drop "; charset=..."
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

MeshFormat sniff_format(const std::string& bytes) {
  Sv s(bytes);
  if (s.substr(0, 5) == "DRACO") return MeshFormat::Draco;
  if (s.substr(0, 3) == "ply" && s.size() > 3 && (s[3] == '\n' || s[3] == '\r')) return MeshFormat::Ply;
  if (s.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, s.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = bswap32(n);
    if (84 + 50ull * n == s.size()) return MeshFormat::Stl;  // binary STL, whatever its header says
  }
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

static RawMesh read_by_format(const std::string& bytes, MeshFormat format, FaceAttributes* attr,
                              long long max_faces);

RawMesh read_mesh(const std::string& path) {
  std::string bytes = read_file(path);
  MeshFormat f = format_from_extension(path);
  return read_mesh_from_memory(bytes, f);
}

RawMesh read_mesh_from_memory(const std::string& bytes, MeshFormat format, FaceAttributes* attr,
                              long long max_faces) {
  // application/octet-stream → Draco and text/plain → OBJ are guesses: let unmistakable
  // content (a PLY/OFF/STL/JSON/Draco signature) override them.
  if (format == MeshFormat::Unknown) {
    format = sniff_format(bytes);
  } else if ((format == MeshFormat::Draco && bytes.compare(0, 5, "DRACO") != 0) ||
             format == MeshFormat::Obj) {
    MeshFormat sniffed = sniff_format(bytes);
    if (sniffed != MeshFormat::Unknown && sniffed != MeshFormat::Obj) format = sniffed;
  }
  if (attr) *attr = {};
  try {
    return read_by_format(bytes, format, attr, max_faces);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw IOError(std::string("io: ") + to_string(format) + ": out of memory while reading (the input declares more data than it holds?)");
  } catch (const std::length_error&) {
    throw IOError(std::string("io: ") + to_string(format) + ": the input declares an impossible size");
  }
}

static RawMesh read_by_format(const std::string& bytes, MeshFormat format, FaceAttributes* attr,
                              long long max_faces) {
  switch (format) {
    case MeshFormat::Obj: return read_obj(bytes);
    case MeshFormat::Off: return read_off(bytes);
    case MeshFormat::Ply: return read_ply(bytes, attr);
    case MeshFormat::Stl: return read_stl(bytes);
    case MeshFormat::Draco: return read_draco(bytes, max_faces);
    case MeshFormat::Json: return read_json_mesh(bytes, max_faces);  // streamed, no DOM
    default: throw IOError("io: cannot tell the mesh format from the content (expected OBJ, OFF, PLY, STL, Draco or JSON)");
  }
}

RawMesh mesh_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InvalidInput("io: a JSON mesh must be an object with \"vertices\" and \"faces\"");
  auto vit = j.find("vertices");
  if (vit == j.end() || !vit->is_array())
    throw InvalidInput("io: JSON mesh needs \"vertices\": an array of [x, y, z]", "vertices");
  auto fit = j.find("faces");
  if (fit == j.end() || !fit->is_array())
    throw InvalidInput("io: JSON mesh needs \"faces\": an array of vertex index arrays", "faces");
  RawMesh m;
  m.V.reserve(vit->size());
  for (size_t i = 0; i < vit->size(); ++i) {
    const auto& v = (*vit)[i];
    std::string name = "vertices[" + std::to_string(i) + "]";
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      throw InvalidInput("io: " + name + " must be an array of 3 numbers", name);
    m.V.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  m.F.reserve(fit->size());
  for (size_t f = 0; f < fit->size(); ++f) {
    const auto& face = (*fit)[f];
    std::string name = "faces[" + std::to_string(f) + "]";
    if (!face.is_array()) throw InvalidInput("io: " + name + " must be an array of vertex indices", name);
    std::vector<int> idx;
    idx.reserve(face.size());
    for (size_t k = 0; k < face.size(); ++k) {
      std::string el = name + "[" + std::to_string(k) + "]";
      const auto& x = face[k];
      if (!x.is_number_integer()) throw InvalidInput("io: " + el + " must be an integer", el);
      if (x.is_number_unsigned() ? x.get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())
                                 : (x.get<int64_t>() < std::numeric_limits<int>::min() ||
                                    x.get<int64_t>() > std::numeric_limits<int>::max()))
        throw InvalidInput("io: " + el + " does not fit in a 32-bit index", el);
      idx.push_back(static_cast<int>(x.get<int64_t>()));
    }
    m.F.push_back(std::move(idx));
  }
  return m;
}

nlohmann::json mesh_to_json(const PolyMesh& m) {
  nlohmann::json V = nlohmann::json::array(), F = nlohmann::json::array();
  for (const auto& p : m.V) V.push_back({p.x(), p.y(), p.z()});
  for (const auto& f : m.F) F.push_back(f);
  return {{"vertices", std::move(V)}, {"faces", std::move(F)}};
}

void write_mesh(const std::string& path, const PolyMesh& m, const FaceAttributes& attr, const WriteOptions& wo) {
  MeshFormat f = format_from_extension(path);
  if (f == MeshFormat::Unknown)
    throw IOError("io: cannot tell the output format from '" + path + "' (use .obj, .off, .ply, .stl, .drc or .json)");
  write_file(path, write_mesh_to_memory(m, f, attr, wo));
}

std::string write_mesh_to_memory(const PolyMesh& m, MeshFormat format, const FaceAttributes& attr,
                                 const WriteOptions& wo) {
  switch (format) {
    case MeshFormat::Obj: return write_obj(m);
    case MeshFormat::Off: return write_off(m);
    case MeshFormat::Ply: return write_ply(m, attr, wo.binary);
    case MeshFormat::Stl: return write_stl(m, wo.binary);
    case MeshFormat::Draco: return write_draco(m, wo.draco_quantization_bits);
    case MeshFormat::Json: return mesh_to_json(m).dump();
    default: throw IOError("io: no writer for an unknown format");
  }
}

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

}  // namespace dupin
