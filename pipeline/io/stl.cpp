// Stage 0 I/O, STL: binary and ascii reader (corners unshared; validation welds them) and
// writer (n-gons ear-clipped).
#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/emit.h"
#include "io/formats.h"
#include "io/scanner.h"
#include "io/triangulate.h"

namespace dupin::io {

uint32_t stl_binary_count(Sv s) {
  uint32_t n;
  std::memcpy(&n, s.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = bswap32(n);
  return n;
}

namespace {

bool stl_is_binary(Sv s) {
  if (s.size() < 84) return false;
  if (84 + 50ull * stl_binary_count(s) == s.size()) return true;  // exact size: binary even if it starts with "solid"
  size_t i = 0;
  while (i < s.size() && is_ws(s[i])) ++i;
  return lower(s.substr(i, 5)) != "solid";
}

RawMesh read_stl_binary(Sv s) {
  RawMesh m;
  const uint32_t n = stl_binary_count(s);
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

RawMesh read_stl_ascii(Sv s) {
  RawMesh m;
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

}  // namespace

RawMesh read_stl(Sv s) { return stl_is_binary(s) ? read_stl_binary(s) : read_stl_ascii(s); }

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

}  // namespace dupin::io
