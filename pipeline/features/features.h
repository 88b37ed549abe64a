// Stage 1b: feature curves — the creases of the input (edges whose dihedral angle reaches the
// feature angle) and the edges a user names, joined into chains between corners. Later stages
// read them: curvature takes no crease curvature from them (each side keeps its own shape),
// extraction splits the cells they cross (so every feature edge is covered by output edges and no
// panel bends over it), planarization keeps the vertices on them and fixes the corners.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

struct FeatureOptions {
  bool detect = true;            //!< creases from the dihedral angle (false: only `edges`)
  //! An interior edge whose faces' normals differ by this much (less half a degree, so that a
  //! fold drawn at exactly this angle counts) ... Edges continuing a crease join it from 3/4 of
  //! the angle on (a fold across a curved plate is sharpest at one point).
  double angle_deg = 30;
  double corner_angle_deg = 30;  //!< a chain vertex turning by more than this is a corner
  //! ... and bends at least this many times more than the smooth edges of its two triangles: a
  //! design crease stands out from its neighbours (a box edge: 90° next to 0°), while a coarse
  //! smooth surface or a scan bends its neighbours almost as much.
  double min_contrast = 10;
  //! Detected chains shorter than this fraction of the bbox diagonal are dropped: the bumps and
  //! ridges of a scan, a tessellation's sharp corner cells, are not a building's lines.
  double min_chain_length = 0.1;
  //! The output's cell diameter (mesh units; the driver sets it, 0 = unknown). When the detected
  //! creases would cut more than max_cut_fraction of the cells (crease length × cell size / area:
  //! a faceted model, creases closer together than the cells), detection is dropped
  //! (FeatureCurves::too_dense) and the surface is remeshed as a smooth one.
  double cell_size = 0;
  double max_cut_fraction = 0.5;
  //! Feature edges given by the user, as pairs of vertex indices of the mesh; a pair that is not
  //! an edge of the mesh is an error (InvalidInput naming the item).
  std::vector<std::array<int, 2>> edges;
};

//! Valid values of FeatureOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<FeatureOptions> kFeatureOptionRanges[] = {
    {"feature_angle", &FeatureOptions::angle_deg, Range::left_open(0, 180)},
    {"feature_corner_angle", &FeatureOptions::corner_angle_deg, Range::closed(0, 180), OptionUse::Internal},
    {"min_contrast", &FeatureOptions::min_contrast, Range::at_least(0), OptionUse::Internal},
    {"min_chain_length", &FeatureOptions::min_chain_length, Range::at_least(0), OptionUse::Internal},
    {"cell_size", &FeatureOptions::cell_size, Range::at_least(0), OptionUse::Internal},
    {"max_cut_fraction", &FeatureOptions::max_cut_fraction, Range::at_least(0), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<FeatureOptions>> option_ranges<FeatureOptions>() {
  return kFeatureOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const FeatureOptions& opt, const OptionScope& scope = {"features"}) {
  check_ranges(opt, scope);
}

struct FeatureCurves {
  std::vector<uint8_t> is_feature_edge;  //!< #E (TriTopology edge ids): 1 on a feature edge
  std::vector<uint8_t> valence;          //!< #V number of feature edges at the vertex
  //! #V 1 where a chain starts or ends: valence 1 or ≥ 3, a sharp turn, or where a chain meets the
  //! boundary. Planarization keeps these vertices where they are.
  std::vector<uint8_t> is_corner;
  //! Each chain as its vertices in order; a closed chain repeats its first vertex at the end.
  std::vector<std::vector<int>> chains;
  int num_feature_edges = 0, num_detected = 0, num_given = 0, num_corners = 0;
  int num_dropped = 0;      //!< detected edges dropped as noise (short chains, too dense)
  bool too_dense = false;   //!< detection dropped: creases closer together than the cells
  double cut_fraction = 0;  //!< detected crease length × cell size / area (0 when not known)

  bool empty() const { return num_feature_edges == 0; }
  //! The feature edges as vertex pairs (for planarization's projection onto them).
  std::vector<std::array<int, 2>> edge_list(const TriMesh& m, const TriTopology& t) const;
};

//! Detects and joins the feature curves of `m`. Throws InvalidInput for an option outside its
//! range or a given edge that is not an edge of the mesh.
FeatureCurves detect_feature_curves(const TriMesh& m, const TriTopology& t, const FeatureOptions& opt = {});

}  // namespace dupin
