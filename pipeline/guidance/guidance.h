// Size guidance: a per-vertex factor on the global hex size from a size field, per-vertex
// multipliers and attractors, and the panel diameters measured against size limits afterwards.
// docs/guidance.md "Panel size".
//
// Combination: m(v) = field(v) · attractors(v), where field(v) = size_field[v] / hex_size or
// size_multiplier[v] (1 when neither is given), and attractors(v) is the min (default) or the
// product of every attractor's factor at v (1 without attractors). m is then clamped to
// [min_multiplier, max_multiplier]. An attractor's factor at distance d (Euclidean, from the vertex
// to its nearest point or polyline segment, model units) is factor + (1 − factor)·w(d / radius)
// with w(t) = t (linear) or 3t² − 2t³ (smooth) for t < 1, and 1 from the radius on.
#pragma once
#include <cstdint>
#include <vector>

#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

enum class Falloff : uint8_t { Linear = 0, Smooth };
enum class AttractorCombine : uint8_t { Min = 0, Product };

//! A point (one point) or polyline (several, joined in order) attractor, model units.
struct Attractor {
  std::vector<Vec3> points;
  double radius = 1;    //!< beyond this distance the factor is 1 (> 0)
  Falloff falloff = Falloff::Linear;
  double factor = 0.5;  //!< size factor at the attractor: 0.5 = half-size cells there (> 0)
};

struct GuidanceOptions {
  std::vector<double> size_field;       //!< #input vertices, target hex diameter (model units, > 0); empty = none
  std::vector<double> size_multiplier;  //!< #input vertices, factor on the global size (> 0); empty = none
  std::vector<Attractor> attractors;
  AttractorCombine combine = AttractorCombine::Min;  //!< how several attractors' factors combine
  double min_multiplier = 0.1;  //!< the combined factor is clamped to [min_multiplier, max_multiplier]
  double max_multiplier = 10;
  double max_panel_diameter = 0;  //!< model units, 0 = off: caps the planned size, faces above are reported
  double min_panel_diameter = 0;  //!< model units, 0 = off: floors the planned size, faces below are reported

  //! Whether any per-vertex size input is given (the limits alone need no field).
  bool has_field() const { return !size_field.empty() || !size_multiplier.empty() || !attractors.empty(); }
};

//! A max_panel_diameter plans the cells at most this fraction of it: reshaping and the metric's
//! anisotropy make a face's diameter a little larger than its cell's hex diameter.
inline constexpr double kPlannedDiameterMargin = 0.85;

//! Valid values of GuidanceOptions (core/option_range.h), by request-parameter name.
inline constexpr OptionRange<GuidanceOptions> kGuidanceOptionRanges[] = {
    {"max_panel_diameter", &GuidanceOptions::max_panel_diameter, Range::closed(0, 1e12)},
    {"min_panel_diameter", &GuidanceOptions::min_panel_diameter, Range::closed(0, 1e12)},
    {"min_multiplier", &GuidanceOptions::min_multiplier, Range::closed(1e-3, 1), OptionUse::Internal},
    {"max_multiplier", &GuidanceOptions::max_multiplier, Range::closed(1, 1e3), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<GuidanceOptions>> option_ranges<GuidanceOptions>() {
  return kGuidanceOptionRanges;
}
//! Throws InvalidInput for an option outside its range, min_panel_diameter above a set
//! max_panel_diameter, a size value that is not positive and finite ("params.size_field[3]"), an
//! attractor without points, with a non-finite point or a radius or factor that is not positive.
void check_options(const GuidanceOptions& opt, const OptionScope& scope = {"guidance"});
//! Throws InvalidInput ("params.size_field") when a per-vertex array's length is not `num_vertices`.
void check_vertex_count(const GuidanceOptions& opt, int num_vertices, const OptionScope& scope = {"guidance"});

struct GuidanceResult {
  std::vector<double> multiplier;  //!< #V of the validated mesh; empty without a field
  double min = 1, max = 1;         //!< of `multiplier`, after clamping
  int clamped = 0;                 //!< vertices whose factor was clamped to the range
};

//! The size factor of every validated vertex: the raw per-vertex arrays are read through
//! `source_vertex` (#V, the raw vertex each validated vertex comes from), attractor distances on
//! `m`'s positions (model units). `hex_size` (model units) turns size_field into factors.
GuidanceResult compute_size_multiplier(const TriMesh& m, const std::vector<int>& source_vertex, double hex_size,
                                       const GuidanceOptions& opt);

//! Factor of one attractor at point p (the falloff above).
double attractor_factor(const Attractor& a, const Vec3& p);

//! #F per-face factor: the geometric mean of its three vertices' factors (empty in, empty out).
std::vector<double> face_multipliers(const TriMesh& m, const std::vector<double>& vertex_multiplier);

//! Panel diameters (largest vertex-to-vertex distance of each face, model units) against the limits.
struct PanelSizes {
  double min = 0, p10 = 0, median = 0, p90 = 0, max = 0;
  int num_above = 0, num_below = 0;    //!< faces above max_panel_diameter / below min_panel_diameter
  std::vector<int> above, below;       //!< their indices, ascending, at most kMaxListed each
  int worst_face = -1;                 //!< the face farthest outside (by ratio), −1 when none
  double worst_diameter = 0;
  std::vector<uint8_t> outside;        //!< #F 1 when outside the limits (empty when no limit is set)
  static constexpr int kMaxListed = 1000;
};
PanelSizes measure_panel_sizes(const std::vector<double>& diameter, double min_diameter, double max_diameter);

}  // namespace dupin
