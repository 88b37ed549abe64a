// Stage 0 I/O, OFF: ascii OFF / 4OFF reader (binary OFF and nOFF are refused) and writer.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/emit.h"
#include "io/formats.h"
#include "io/scanner.h"

namespace dupin::io {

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

}  // namespace dupin::io
