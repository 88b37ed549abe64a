// Cut sheets as SVG (sheets.h): y flipped per sheet so the parts' coordinates are written as they are.
#include "io/emit.h"
#include "io/sheets.h"

namespace dupin {
namespace {

void attr(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  io::put_double(out, v);
  out += '"';
}

}  // namespace

std::string write_sheets_svg(const SheetLayout& s) {
  const double gap = s.spacing > 0 ? s.spacing : 0.05 * s.height;
  const double total = s.num_sheets > 0 ? s.num_sheets * s.height + (s.num_sheets - 1) * gap : s.height;
  const double stroke = 0.001 * std::max(s.width, s.height);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"";
  attr(out, "width", s.width);
  attr(out, "height", total);
  out += " viewBox=\"0 0 ";
  io::put_double(out, s.width);
  out += ' ';
  io::put_double(out, total);
  out += "\">\n";
  for (int k = 0; k < s.num_sheets; ++k) {
    out += "<g id=\"sheet-" + std::to_string(k) + "\" class=\"sheet\" transform=\"translate(0 ";
    io::put_double(out, k * (s.height + gap) + s.height);
    out += ") scale(1 -1)\" fill=\"none\" stroke=\"#000\"";
    attr(out, "stroke-width", stroke);
    out += ">\n<rect class=\"border\" x=\"0\" y=\"0\"";
    attr(out, "width", s.width);
    attr(out, "height", s.height);
    out += " stroke=\"#999\"/>\n";
    for (const auto& p : s.parts) {
      if (p.sheet != k) continue;
      const std::string id = std::to_string(p.id);
      out += "<polygon id=\"panel-" + id + "\" class=\"panel\" data-panel=\"" + id + "\" points=\"";
      for (size_t i = 0; i < p.outline.size(); ++i) {
        if (i) out += ' ';
        io::put_double(out, p.outline[i].x());
        out += ',';
        io::put_double(out, p.outline[i].y());
      }
      out += "\"/>\n<text class=\"label\" data-panel=\"" + id + "\" transform=\"translate(";
      io::put_double(out, p.offset.x());
      out += ' ';
      io::put_double(out, p.offset.y());
      out += ") scale(1 -1)\" stroke=\"none\" fill=\"#c00\"";
      attr(out, "font-size", s.text_height);
      out += " font-family=\"sans-serif\" text-anchor=\"middle\" dominant-baseline=\"middle\">" + id + "</text>\n";
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace dupin
