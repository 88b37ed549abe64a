// Stage 6: exact hex extraction (paper §6 "Hex-Mesh Generation", docs/method.md "Extraction"):
// the hexagonal tiling overlaid on every triangle's (a, b) image with a CGAL Arrangement_2 over
// an exact kernel (extract/arrangement.cpp; or, as an option, the same faces by exact clipping),
// lifted by barycentric interpolation, stitched across edges and cuts through the integer
// transitions.
//
// Input conventions: ParamResult as in param/param.h, exactly seamless (checked; SolverError
// otherwise). Flipped or zero-area triangles of the map (and a ring around them) are covered by
// one non-hex "fill" face per region (flagged singular) instead of failing.
#pragma once
#include <array>
#include <vector>

#include "core/cancel.h"
#include "core/option_range.h"
#include "curvature/metric.h"
#include "features/features.h"
#include "param/param.h"

namespace dupin {

//! How each triangle is overlaid with the hex tiling; both give the same faces, exactly.
enum class ExtractOverlay {
  Arrangement,  //!< CGAL Arrangement_2 of the triangle and hex edges, exact kernel (paper §6)
  Clipping,     //!< the triangle clipped by each nearby cell's six bisectors (exact signs); faster
};

struct ExtractOptions {
  //! The clipper by default: the same faces (tests and the shared meshes agree bit for bit), 4–6×
  //! faster (a 50k-triangle mesh: 0.36 s against 2.1 s), and a retry after a failed stitching
  //! costs that much less again.
  ExtractOverlay overlay = ExtractOverlay::Clipping;
  double sliver_fraction = 0.05;  //!< boundary cells with less than this fraction of a full cell's
                                  //!< (q-)area are merged into a neighbour
  double boundary_corner_angle_deg = 30;  //!< input boundary vertices turning by more than this
                                          //!< stay output vertices (so the result follows the
                                          //!< boundary's corners); smoother ones are dropped
  //! A cell corner a feature curve cuts off as a small triangle goes onto the curve (the cells
  //! beside a feature become bricks); boundary_tips: the same where the boundary cuts it off.
  //! The driver sets them with the field's align_features / align_boundary.
  bool feature_tips = false;
  bool boundary_tips = false;
};

//! Valid values of ExtractOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<ExtractOptions> kExtractOptionRanges[] = {
    {"sliver_fraction", &ExtractOptions::sliver_fraction, Range::half_open(0, 1)},
    {"boundary_corner_angle_deg", &ExtractOptions::boundary_corner_angle_deg, Range::closed(0, 180), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<ExtractOptions>> option_ranges<ExtractOptions>() {
  return kExtractOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const ExtractOptions& opt, const OptionScope& scope = {"extract"}) {
  check_ranges(opt, scope);
}

//! Per output vertex: where it sits and where reshaping may move it.
struct HexVertex {
  int face = -1;                 //!< input triangle containing it
  Vec3 bary = Vec3::Zero();      //!< barycentric coordinates in that triangle
  Vec2 lattice = Vec2::Zero();   //!< (a, b) in that triangle's chart
  bool boundary = false;         //!< lies on the input boundary (clipped cell corner)
  bool feature = false;          //!< lies on a feature curve of the input
  bool feature_corner = false;   //!< an input feature corner (kept where it is)
  //! The three lines of motion (hex edges at this vertex), -1 where the edge was clipped.
  std::array<int, 3> neighbor{-1, -1, -1};
  //! Lifted alternative positions when moving away from `neighbor[i]` along that edge by δ·R:
  //! [i][0] at δ = 1/4 (rectangular "brick"), [i][1] at δ = 1/2 (concave). δ = 0 is the vertex.
  std::array<std::array<Vec3, 2>, 3> alternative{};
  std::array<Vec3, 3> direction{};  //!< unit 3D direction of each line (toward the alternatives)
  //! Input triangle containing each alternative (-1 where the line is missing); reshaping's
  //! curvature vote reads the classes of these faces.
  std::array<std::array<int, 2>, 3> alternative_face{{{-1, -1}, {-1, -1}, {-1, -1}}};
  bool hex = false;  //!< a lattice hex vertex (has lines of motion); false for boundary crossings
};

struct HexFace {
  Eigen::Vector2i cell{0, 0};  //!< lattice cell (integer hex center) in the chart of `source_face`
  int source_face = -1;        //!< input triangle containing the cell center (or most of the cell)
  CurvatureClass curvature = CurvatureClass::Planar;
  bool singular = false;       //!< a singular (non-hex) cell around a ±1/6 singularity, or a
                               //!< fill face over flipped/degenerate triangles of the map
  bool boundary = false;       //!< clipped by the input boundary
  bool feature = false;        //!< split by a feature curve (a side lies on it)
};

struct ExtractReport {
  int num_faces = 0, num_vertices = 0, num_singular_faces = 0, num_boundary_faces = 0;
  int merged_slivers = 0;
  int merged_thin_cells = 0;    //!< cells left with < 3 corners, merged into a neighbour
  int euler_characteristic = 0;
  int num_pieces = 0;           //!< (triangle ∩ cell) polygons before stitching
  int exact_fallbacks = 0;      //!< sign tests the floating-point filter could not decide (ties)
  int unusable_triangles = 0;   //!< flipped or degenerate in the map; covered by fill faces
  int filled_regions = 0;       //!< regions of unusable triangles (with a ring around them)
  int absorbed_regions = 0;     //!< of those, merged into their only neighbouring cell(s)
  int collapsed_tips = 0;       //!< cell corners cut off by a feature (or the boundary) put onto it
};

struct HexMesh {
  PolyMesh mesh;
  std::vector<HexVertex> vertex_info;  //!< #V of mesh
  std::vector<HexFace> face_info;      //!< #F of mesh
  ExtractReport report;
};

//! `features` (features/features.h): lattice cells crossed by a feature curve are split along
//! it, so every feature edge is covered by output edges and no face has vertices on both sides.
HexMesh extract_hex_mesh(const TriMesh& m, const TriTopology& t, const CurvatureResult& curvature,
                         const ParamResult& param, const ExtractOptions& opt = {},
                         const CancelToken* cancel = nullptr, const ProgressCallback& progress = {},
                         const FeatureCurves* features = nullptr);

}  // namespace dupin
