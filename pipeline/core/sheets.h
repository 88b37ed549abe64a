// Flat parts laid out on sheets: what the fabrication stage produces and the cut-sheet writers
// (io/sheets.h) draw. Plain data, so the stage knows no file format and io/ knows no stage.
#pragma once
#include <vector>

#include "core/mesh.h"

namespace dupin {

//! One part on a sheet: a closed outline and the id written on it.
struct SheetPart {
  int id = 0;                 //!< the label (a panel id)
  int sheet = 0;              //!< which sheet, 0-based
  std::vector<Vec2> outline;  //!< #corners, closed implicitly, counter-clockwise, sheet coordinates
  Vec2 offset = Vec2::Zero(); //!< sheet position of the part's own frame origin (where the label sits)
};

//! Sheets of width × height, coordinates per sheet from its bottom-left corner (y up), model units.
struct SheetLayout {
  double width = 0, height = 0;
  double spacing = 0;      //!< gap between parts and to the sheet's border
  double text_height = 0;  //!< height of the id labels
  int num_sheets = 0;
  std::vector<SheetPart> parts;
};

}  // namespace dupin
