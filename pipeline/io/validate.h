// Stage 0 validation and repair: turns a raw polygon soup into a clean manifold TriMesh or
// throws an error naming the element and the reason. Every repair is listed in the report.
#pragma once
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

struct ValidateOptions {
  double weld_tolerance = 1e-7;   //!< weld vertices closer than this × bbox diagonal (Rhino splits them)
  double min_face_area = 1e-14;   //!< faces below this × bbox diagonal² are dropped as zero-area
  int max_faces = 2'000'000;      //!< triangle limit after triangulation; above → TooLarge
  bool fix_orientation = true;    //!< flip faces to make orientation consistent per component
  bool drop_unreferenced = true;  //!< remove vertices no face uses
  bool split_nonmanifold_vertices = false;  //!< bow-tie vertex: split it per fan (repair) instead of TopologyError
};

//! Valid values of ValidateOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<ValidateOptions> kValidateOptionRanges[] = {
    {"weld_tolerance", &ValidateOptions::weld_tolerance, Range::closed(0, 0.1)},
    {"min_face_area", &ValidateOptions::min_face_area, Range::at_least(0), OptionUse::Internal},
    {"max_faces", &ValidateOptions::max_faces, Range::closed(1, 1e8)},
};
template <>
constexpr std::span<const OptionRange<ValidateOptions>> option_ranges<ValidateOptions>() {
  return kValidateOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const ValidateOptions& opt, const OptionScope& scope = {"validate"}) {
  check_ranges(opt, scope);
}

struct Repair {
  std::string kind;     //!< "weld", "collapse_repeated_corner", "drop_degenerate", "split_pinched_face",
                        //!< "triangulate", "drop_zero_area", "drop_duplicate_face", "flip",
                        //!< "orient_outward", "split_nonmanifold_vertex", "drop_unreferenced"
  std::string message;  //!< human readable, names the elements
  int count = 0;
};

struct ValidationReport {
  std::vector<Repair> repairs;
  int input_vertices = 0, input_faces = 0;
  int output_vertices = 0, output_faces = 0;
  int components = 0, boundary_loops = 0, euler_characteristic = 0;
};

struct ValidatedMesh {
  TriMesh mesh;
  TriTopology topology;
  std::vector<int> component;  //!< #F component id
  std::vector<int> source_face;    //!< #F input face (index into raw.F) each triangle comes from
  std::vector<int> source_vertex;  //!< #V input vertex (index into raw.V) each vertex comes from
  //! #raw.V the input vertex each input vertex was welded onto (itself when kept): input vertex i
  //! is every vertex v with source_vertex[v] == welded_onto[i] (several after a bow-tie split,
  //! none when dropped).
  std::vector<int> welded_onto;
  ValidationReport report;
};

//! Runs the passes of repair.h in order (linear time): empty / face limit / finite coordinates /
//! indices → weld (spatial hash grid) → collapse repeated corners → triangulate (ear clipping,
//! best-fit plane) → drop zero-area and duplicate triangles → non-manifold edges → orientation
//! (BFS per component, majority kept; closed components face outward) → non-manifold vertices →
//! drop unreferenced.
//! Element names in messages are input indices ("faces[7]" is raw.F[7], "vertices[3]" raw.V[3]).
//! Throws InvalidInput (NaN/Inf, index out of range or negative, a vertex repeated in a face,
//! face with < 3 vertices, empty), TooLarge (face limit), TopologyError (non-manifold edge/vertex,
//! unorientable, inconsistent orientation with fix_orientation off, nothing left after repairs).
//! Several components are fine: they are counted, `component` labels them. `cancel` is checked
//! between the passes (each linear).
ValidatedMesh validate_mesh(const PolyMesh& raw, const ValidateOptions& opt = {}, const CancelToken* cancel = nullptr);

}  // namespace dupin
