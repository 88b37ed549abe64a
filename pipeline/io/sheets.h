// Cut sheets as files: SVG (sheets stacked top to bottom) and DXF R12 (sheets side by side),
// every part's outline closed with its id as text (docs/fabrication.md "Cut sheets").
#pragma once
#include <string>

#include "core/sheets.h"

namespace dupin {

enum class SheetFormat : uint8_t { Unknown, Svg, Dxf };

//! By the path's extension, case ignored: .svg, .dxf; Unknown otherwise.
SheetFormat sheet_format_from_path(const std::string& path);

//! One <svg> in user units = model units: sheet k is <g id="sheet-k" class="sheet"> whose transform
//! flips y and moves it down by k × (height + spacing); inside it, coordinates are the sheet's own.
//! Each part is <polygon id="panel-<id>" class="panel" data-panel="<id>" points="x,y ..."> and a
//! <text class="label" data-panel="<id>"> at its offset. Numbers are shortest round-trip decimals.
std::string write_sheets_svg(const SheetLayout& s);

//! DXF R12 (AC1009) ENTITIES: sheet k's border on layer SHEETS, shifted right by
//! k × (width + spacing); each part a closed POLYLINE on layer PANELS followed by its TEXT
//! (centred, height text_height) on layer LABELS. R12 has no LWPOLYLINE (R14), so POLYLINE/VERTEX.
std::string write_sheets_dxf(const SheetLayout& s);

//! The format's writer; throws InvalidInput for Unknown.
std::string write_sheets_to_memory(const SheetLayout& s, SheetFormat f);
//! Writes by the path's extension; throws InvalidInput for another extension, IOError on failure.
void write_sheets(const std::string& path, const SheetLayout& s);

}  // namespace dupin
