// Stage 7: hex reshaping (paper §5.3, §6 "Reshaping", Fig. 3, 11, 13; docs/method.md "Reshaping"):
// per vertex pick the line of motion best aligned with G_u (a matching: both ends agree), vote δ
// by the curvature classes around it (0 convex, ¼ rectangular, ½ concave), move and lift.
#pragma once
#include <vector>

#include "core/option_range.h"
#include "extract/extract.h"
#include "measure/measure.h"  // HexShape, classify_hex_shape

namespace dupin {

struct ReshapeOptions {
  bool enabled = true;        //!< off → keep the convex hexagons
  bool smooth_blend = true;   //!< blend δ over the vertex's neighbourhood (Fig. 11) instead of a hard vote
  int blend_rings = 1;        //!< rings of neighbouring vertices averaged when blending
  double min_alignment = 0.0; //!< |cos| between the chosen line and G_u below which a vertex
                              //!< stays put (0 = always move, as the paper does)
};

//! Valid values of ReshapeOptions' numbers (core/option_range.h), set by code; the request sets
//! its booleans (api/options.cpp).
inline constexpr OptionRange<ReshapeOptions> kReshapeOptionRanges[] = {
    {"blend_rings", &ReshapeOptions::blend_rings, Range::at_least(0), OptionUse::Internal},
    {"min_alignment", &ReshapeOptions::min_alignment, Range::closed(0, 1), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<ReshapeOptions>> option_ranges<ReshapeOptions>() {
  return kReshapeOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const ReshapeOptions& opt, const OptionScope& scope = {"reshape"}) {
  check_ranges(opt, scope);
}

struct ReshapeReport {
  int convex = 0, rectangular = 0, concave = 0;  //!< hexagons by measured shape
  int split_votes = 0;                           //!< vertices whose three classes all differed
  int matching_conflicts = 0;                    //!< vertices whose preferred edge was not mutual
};

struct ReshapeResult {
  PolyMesh mesh;                       //!< same connectivity as the input HexMesh
  std::vector<double> vertex_delta;    //!< #V δ applied
  std::vector<int> vertex_line;        //!< #V chosen line of motion (0..2, -1 none)
  std::vector<HexShape> face_shape;    //!< #F measured shape (classify_hex_shape)
  ReshapeReport report;
};

//! `cancel` is checked between the passes over the vertices (each linear in the output).
ReshapeResult reshape_hexes(const TriMesh& m, const HexMesh& hex, const CurvatureResult& curvature,
                            const MetricResult& metric, const ReshapeOptions& opt = {},
                            const CancelToken* cancel = nullptr);

}  // namespace dupin
