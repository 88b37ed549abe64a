// Stage 0 I/O, PLY: ascii and binary (either byte order) reader with the face properties
// planarity and red/green/blue, and writer.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/emit.h"
#include "io/formats.h"
#include "io/scanner.h"

namespace dupin::io {

namespace {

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

struct PlyHeader {
  int format = -1;  // 0 ascii, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elems;
  size_t body = 0;  // offset of the first body byte
  int lines = 0;    // header lines, for ascii body line numbers
};

// The header is line based and always ascii.
PlyHeader read_ply_header(Sv s) {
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
  PlyHeader h;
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
      if (w[1] == "ascii") h.format = 0;
      else if (w[1] == "binary_little_endian") h.format = 1;
      else if (w[1] == "binary_big_endian") h.format = 2;
      else throw herr("unknown format " + quote(w[1]));
    } else if (w[0] == "element") {
      long long n;
      if (w.size() < 3 || !parse_int(w[2].data(), w[2].data() + w[2].size(), n) || n < 0)
        throw herr("'element' needs a name and a non-negative count");
      h.elems.push_back({std::string(w[1]), n, {}});
    } else if (w[0] == "property") {
      if (h.elems.empty()) throw herr("'property' before any 'element'");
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
      h.elems.back().props.push_back(pr);
    } else {
      throw herr("unknown keyword " + quote(w[0]));
    }
  }
  if (!ended) throw IOError("io: ply: file ends inside the header (missing 'end_header')");
  if (h.format < 0) throw IOError("io: ply: header has no 'format' line");
  h.body = pos;
  h.lines = line;
  return h;
}

// Body values in the header's encoding: whitespace-separated numbers or binary scalars.
struct PlyBody {
  int format;
  Tokens t;
  PlyBinary b;
  bool read(PlyType type, double& v) { return format == 0 ? t.number(v) : b.read(type, v); }
};

// Which property of an element holds what (-1 when absent).
struct PlyColumns {
  int x = -1, y = -1, z = -1, face = -1, planarity = -1, red = -1, green = -1, blue = -1;
};

PlyColumns ply_columns(const PlyElement& el) {
  const bool is_vertex = el.name == "vertex", is_face = el.name == "face";
  PlyColumns c;
  for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
    const auto& n = el.props[k].name;
    bool list = el.props[k].is_list;
    if (is_vertex && !list && n == "x") c.x = k;
    if (is_vertex && !list && n == "y") c.y = k;
    if (is_vertex && !list && n == "z") c.z = k;
    if (is_face && list && (n == "vertex_indices" || n == "vertex_index")) c.face = k;
    if (is_face && !list && n == "planarity") c.planarity = k;
    if (is_face && !list && n == "red") c.red = k;
    if (is_face && !list && n == "green") c.green = k;
    if (is_face && !list && n == "blue") c.blue = k;
  }
  if (is_vertex && (c.x < 0 || c.y < 0 || c.z < 0))
    throw IOError("io: ply: element 'vertex' lacks property " +
                  std::string(c.x < 0 ? "x" : c.y < 0 ? "y" : "z"));
  if (is_face && c.face < 0) throw IOError("io: ply: element 'face' lacks a 'vertex_indices' list");
  return c;
}

// Reads every record of `el`; vertices and faces go to `m`, face properties to `attr`.
void read_ply_element(const PlyElement& el, const PlyColumns& c, PlyBody& in, size_t file_size,
                      RawMesh& m, FaceAttributes* attr) {
  const bool is_vertex = el.name == "vertex", is_face = el.name == "face";
  const bool want_plan = attr && c.planarity >= 0, want_col = attr && c.red >= 0 && c.green >= 0 && c.blue >= 0;
  for (long long i = 0; i < el.count; ++i) {
    auto truncated = [&]() {
      return IOError("io: ply: file ends in " + el.name + " " + std::to_string(i) + " of " +
                     std::to_string(el.count) + " (truncated or malformed body" +
                     (in.format == 0 ? ", line " + std::to_string(in.t.line) : std::string()) + ")");
    };
    Vec3 pnt = Vec3::Zero();
    std::vector<int> face;
    double plan = 0, rgb[3] = {0, 0, 0};
    for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
      const auto& pr = el.props[k];
      double v;
      if (pr.is_list) {
        if (!in.read(pr.count_type, v)) throw truncated();
        // A list cannot be longer than the bytes left (also keeps the cast below defined).
        if (!(v >= 0) || v != std::floor(v) || v > static_cast<double>(file_size)) throw truncated();
        long long n = static_cast<long long>(v);
        // A list longer than the remaining bytes cannot be genuine: stop before allocating.
        if (in.format != 0 && n * ply_size(pr.type) > in.b.e - in.b.p) throw truncated();
        if (k == c.face) face.reserve(std::min<long long>(n, 64));
        for (long long j = 0; j < n; ++j) {
          if (!in.read(pr.type, v)) throw truncated();
          if (k == c.face) {
            if (v != std::floor(v) || !(std::abs(v) < 9e18)) throw truncated();
            face.push_back(checked_index(static_cast<long long>(v), "ply face " + std::to_string(i)));
          }
        }
      } else {
        if (!in.read(pr.type, v)) throw truncated();
        if (k == c.x) pnt.x() = v;
        else if (k == c.y) pnt.y() = v;
        else if (k == c.z) pnt.z() = v;
        else if (k == c.planarity) plan = v;
        else if (k == c.red) rgb[0] = v;
        else if (k == c.green) rgb[1] = v;
        else if (k == c.blue) rgb[2] = v;
      }
    }
    if (is_vertex) m.V.push_back(pnt);
    if (is_face) {
      m.F.push_back(std::move(face));
      if (want_plan) attr->planarity.push_back(plan);
      if (want_col) {
        std::array<uint8_t, 3> col;
        for (int q = 0; q < 3; ++q) col[q] = rgb[q] >= 0 ? static_cast<uint8_t>(std::min(rgb[q], 255.0)) : 0;
        attr->color.push_back(col);
      }
    }
  }
}

}  // namespace

RawMesh read_ply(Sv s, FaceAttributes* attr) {
  const PlyHeader h = read_ply_header(s);
  RawMesh m;
  const size_t body = s.size() - h.body;
  const bool swap = (h.format == 1) != (std::endian::native == std::endian::little);
  PlyBody in{h.format, Tokens{s.data() + h.body, s.data() + s.size()},
             PlyBinary{reinterpret_cast<const unsigned char*>(s.data() + h.body),
                       reinterpret_cast<const unsigned char*>(s.data() + s.size()), swap}};
  in.t.hash_comments = false;
  in.t.line = h.lines + 1;
  for (const auto& el : h.elems) {
    const PlyColumns c = ply_columns(el);
    // An element without properties occupies no bytes: nothing to read, however large its count
    // (looping over a claimed 10^13 of them would hang the reader).
    if (el.props.empty()) continue;
    if (el.name == "vertex") m.V.reserve(safe_reserve(el.count, body, 3));
    if (el.name == "face") m.F.reserve(safe_reserve(el.count, body, 4));
    read_ply_element(el, c, in, s.size(), m, attr);
  }
  return m;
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

}  // namespace dupin::io
