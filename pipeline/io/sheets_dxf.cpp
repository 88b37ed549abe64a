// Cut sheets as DXF R12 (sheets.h): group-code/value line pairs, ENTITIES only (R12 readers
// create the layers they meet).
#include "io/emit.h"
#include "io/sheets.h"

namespace dupin {
namespace {

struct Dxf {
  std::string out;
  void code(int c, const std::string& v) { out += std::to_string(c) + "\n" + v + "\n"; }
  void num(int c, double v) {
    out += std::to_string(c) + "\n";
    io::put_double(out, v);
    out += '\n';
  }
  void point(int c, double x, double y) {
    num(c, x);
    num(c + 10, y);
    num(c + 20, 0.0);
  }
  void polyline(const char* layer, const std::vector<Vec2>& q, double dx) {
    code(0, "POLYLINE");
    code(8, layer);
    code(66, "1");  // vertices follow
    point(10, 0, 0);
    code(70, "1");  // closed
    for (const auto& p : q) {
      code(0, "VERTEX");
      code(8, layer);
      point(10, p.x() + dx, p.y());
    }
    code(0, "SEQEND");
    code(8, layer);
  }
};

}  // namespace

std::string write_sheets_dxf(const SheetLayout& s) {
  const double gap = s.spacing > 0 ? s.spacing : 0.05 * s.width;
  Dxf d;
  d.code(0, "SECTION");
  d.code(2, "HEADER");
  d.code(9, "$ACADVER");
  d.code(1, "AC1009");
  d.code(0, "ENDSEC");
  d.code(0, "SECTION");
  d.code(2, "ENTITIES");
  for (int k = 0; k < s.num_sheets; ++k)
    d.polyline("SHEETS", {{0, 0}, {s.width, 0}, {s.width, s.height}, {0, s.height}}, k * (s.width + gap));
  for (const auto& p : s.parts) {
    const double dx = p.sheet * (s.width + gap);
    d.polyline("PANELS", p.outline, dx);
    d.code(0, "TEXT");
    d.code(8, "LABELS");
    d.point(10, p.offset.x() + dx, p.offset.y());
    d.num(40, s.text_height);
    d.code(1, std::to_string(p.id));
    d.code(72, "1");  // centred ...
    d.code(73, "2");  // ... on the middle, at the alignment point
    d.point(11, p.offset.x() + dx, p.offset.y());
  }
  d.code(0, "ENDSEC");
  d.code(0, "EOF");
  return d.out;
}

}  // namespace dupin
