// Cut-sheet files by extension (sheets.h); one writer per format in sheets_svg.cpp, sheets_dxf.cpp.
#include "io/sheets.h"

#include <algorithm>
#include <cctype>

#include "core/errors.h"
#include "io/formats.h"

namespace dupin {

SheetFormat sheet_format_from_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos) return SheetFormat::Unknown;
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "svg") return SheetFormat::Svg;
  if (ext == "dxf") return SheetFormat::Dxf;
  return SheetFormat::Unknown;
}

std::string write_sheets_to_memory(const SheetLayout& s, SheetFormat f) {
  switch (f) {
    case SheetFormat::Svg: return write_sheets_svg(s);
    case SheetFormat::Dxf: return write_sheets_dxf(s);
    case SheetFormat::Unknown: break;
  }
  throw InvalidInput("io: cut sheets are written as .svg or .dxf");
}

void write_sheets(const std::string& path, const SheetLayout& s) {
  const SheetFormat f = sheet_format_from_path(path);
  if (f == SheetFormat::Unknown)
    throw InvalidInput("io: cut sheets '" + path + "' must end in .svg or .dxf", "cut_sheets");
  io::write_file(path, write_sheets_to_memory(s, f));
}

}  // namespace dupin
