// Stage 4: globally optimal 6-RoSy field on the abstract curvature shape (Knöppel et al. 2013),
// aligned to the guiding field (paper §5.2, §6 "Alignment").
//
// Discretisation (field.cpp): one unknown z_f = u_f⁶ ∈ ℂ per face, in the face's q-frame.
//   E(z) = Σ_edges w_e |z_g − e^{6i r_h} z_f|²  +  Σ_f λ'_f |z_f − g_f|²
// with r_h = CurvatureShape::connection, w_e = 3ℓ_e² / (2(A_f + A_g)) (the positive "diamond"
// weight: edge length over centroid distance, √3 on equilateral triangles; cotan weights can be
// negative on the anisotropic q-triangles), g_f = e^{6i(arg guide_q + π/2)} and
// λ'_f = alignment_scale · λ_f · A_f / mean(A): λ_f (MetricResult::alignment_weight) is the
// weight of an average-sized face, so the healing length is about sqrt(w/λ) faces.
// One sparse Hermitian solve (L + Λ) z = Λ g; components without any alignment take the smallest
// eigenvector of L (inverse iteration on the same factorisation).
//
// Singularity index at an interior vertex v, in sixths (an exact integer identity):
//   index(v) = −Σ_j p_j − 6·m_v,  m_v = round((Σ_j r_j − defect_v) / 2π),
// sums over the half-edges prev(h_j) crossed going counter-clockwise around v
// (h_j = outgoing_halfedges(v)), p = period_jump, r = connection, defect = angle_defect.
// Σ_v index(v) = 6χ exactly on closed meshes. Boundary rule: boundary vertices carry no index and
// are never singular; with the real-valued boundary turning b_v = (Σ_j δ_j + defect_v)/2π
// (δ_j the residual field rotation across crossing j), Σ_interior index/6 + Σ_boundary b_v = χ.
#pragma once
#include <array>
#include <complex>
#include <vector>

#include "core/cancel.h"
#include "core/option_range.h"
#include "curvature/metric.h"

namespace dupin {

struct FieldOptions {
  bool hard_in_curved = true;  //!< highly curved faces are hard constraints (metric.hard); if
                               //!< false they get the mean weight of the other aligned faces
  double alignment_scale = 1.0;  //!< multiplies every λ_f (1 = the metric's weights as given)
  int eigen_iterations = 30;     //!< inverse-power iterations for components without alignment
  bool cancel_dipoles = true;    //!< re-match edges joining a +1/6 and a −1/6 so both vanish
  //! Rows of cells run along the feature curves (FieldConstraints from feature_constraints):
  //! every face beside a feature edge is a hard constraint with the lattice a-axis on the edge.
  bool align_features = false;
  //! Rows of cells run along the boundary of an open mesh (its faces with a boundary edge are hard
  //! constraints, as beside a feature), so the boundary cells repeat a few shapes.
  bool align_boundary = false;
  //! Guide strokes (polylines near the surface; the driver gives them in working units): faces
  //! whose centroid is within guide_radius of one have their rows along its nearest segment.
  std::vector<std::vector<Vec3>> guide_curves;
  double guide_radius = 0;  //!< the band's half-width (the driver: model units → working; 0 = 1.5 cells)
  double guide_weight = 10; //!< relative to the curvature's pull on an average face
  bool guide_hard = false;  //!< the band's faces are hard constraints
  //! Rows along this direction (its tangent part) where the curvature does not guide: planar faces
  //! and faces whose curvature weight is below a quarter of the mean. Zero = none.
  Vec3 orientation = Vec3::Zero();
  //! A component that no face aligns (all planar or umbilic, no constraint) takes the smoothest
  //! field, whose direction only the eigen-solve's start decides: that start is turned by this
  //! (degrees), and the solve being linear, so is the field. A layout alternative's free choice
  //! (PipelineOptions::variant); 0 = the start as it is.
  double free_rotation_deg = 0;
  //! Elliptic faces (with a face_class) take the target turned by this (degrees): the curvature
  //! shape maps their Dupin ellipse to a circle, which a regular hexagon discretises at any turn
  //! (paper §4, Fig. 8), so the hexagons on such a face stay Dupin hexagons; parabolic and
  //! hyperbolic faces have no such freedom and keep theirs. Kept only when the turned field has
  //! no more singularities than the plain one (the regions between must twist back, and may do
  //! so through new ones). A layout alternative's free choice (PipelineOptions::variant); 0 = the
  //! paper's guide.
  double elliptic_rotation_deg = 0;
};

//! Valid values of FieldOptions (core/option_range.h), all set by code.
inline constexpr OptionRange<FieldOptions> kFieldOptionRanges[] = {
    {"alignment_scale", &FieldOptions::alignment_scale, Range::at_least(0), OptionUse::Internal},
    {"eigen_iterations", &FieldOptions::eigen_iterations, Range::at_least(0), OptionUse::Internal},
    {"guide_radius", &FieldOptions::guide_radius, Range::closed(0, 1e12)},
    {"guide_weight", &FieldOptions::guide_weight, Range::closed(0, 1e6)},
    {"free_rotation_deg", &FieldOptions::free_rotation_deg, Range::half_open(0, 60), OptionUse::Internal},
    {"elliptic_rotation_deg", &FieldOptions::elliptic_rotation_deg, Range::half_open(0, 60), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<FieldOptions>> option_ranges<FieldOptions>() {
  return kFieldOptionRanges;
}
//! Throws InvalidInput for an option outside its range.
inline void check_options(const FieldOptions& opt, const OptionScope& scope = {"field"}) {
  check_ranges(opt, scope);
}

//! Directions the field must follow, per face: where weight[f] > 0 the lattice a-axis (a
//! center-to-center direction, so a row of cells) runs along direction[f], a model-space tangent
//! vector of the face. weight is relative to an average face's curvature alignment (1 = as
//! strong as the curvature pull); hard faces are held to it (alignment error ~1e-4 degrees).
struct FieldConstraints {
  std::vector<Vec3> direction;  //!< #F (ignored where weight is 0)
  std::vector<double> weight;   //!< #F ≥ 0
  std::vector<uint8_t> hard;    //!< #F
  bool empty() const { return direction.empty(); }
};

struct Singularity {
  int vertex = -1;
  int index_sixths = 0;  //!< index in units of 1/6 (+1 → pentagon, −1 → heptagon)
};

struct FieldReport {
  double smoothness_energy = 0, alignment_energy = 0;
  int num_positive = 0, num_negative = 0;  //!< singularities with positive / negative index
  int index_sum_sixths = 0;                //!< Σ indices in sixths (= 6χ on closed meshes)
  // Angle between the field's closest branch and the field target, degrees, per class
  // (indexed by CurvatureClass). Filled only by the overload that is given the face classes.
  std::array<double, 4> mean_alignment_error_deg{}, max_alignment_error_deg{};
  //! Same over all faces with λ_f > 0 (plain mean over faces).
  double mean_alignment_error_all_deg = 0, max_alignment_error_all_deg = 0;
  //! Same over hard (metric.hard) faces only.
  double mean_alignment_error_hard_deg = 0, max_alignment_error_hard_deg = 0;
  int num_aligned_faces = 0, num_hard_faces = 0;
  int eigen_components = 0;  //!< components solved as an eigenproblem (no alignment at all)
  int cancelled_dipoles = 0; //!< adjacent ±1/6 pairs removed by re-matching their edge
  //! FieldConstraints: faces constrained, of them hard, and the largest angle between the a-axis's
  //! closest branch and the wanted direction (degrees) over hard and over soft faces.
  int num_constrained_faces = 0, num_hard_constrained = 0;
  double max_constraint_error_hard_deg = 0, max_constraint_error_soft_deg = 0;
  //! The turn the elliptic faces took (FieldOptions::elliptic_rotation_deg), or 0 when the
  //! turned field had more singularities than the plain one and the plain one was kept.
  double elliptic_rotation_deg = 0;
};

struct FieldResult {
  std::vector<std::complex<double>> power;  //!< #F z = u⁶ in the face's q-frame (unit modulus)
  //! #F representative direction u (angle in the q-frame, in (−π/6, π/6]) of the 6 directions.
  //! The lattice a-axis (center-to-center) follows u; the field target is G_u rotated by 90°, so
  //! hex *edges* (30°, 90°, 150° in the lattice) run along G_u (docs/method.md "Hexagonal
  //! lattice").
  std::vector<double> angle;
  //! #3F per half-edge h (face f, twin h' in face g): the integer p with
  //! angle[g] ≈ angle[f] + connection[h] + p·π/3 (closest branch, except ±1 on the edges of
  //! cancelled dipoles); p[h'] = −p[h]; 0 at boundary.
  std::vector<int> period_jump;
  std::vector<Singularity> singularities;  //!< interior vertices with index ≠ 0, by vertex id
  std::vector<int> vertex_index_sixths;    //!< #V index per vertex (0 on boundary vertices)
  FieldReport report;
};

FieldResult compute_rosy_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                               const CurvatureShape& shape, const FieldOptions& opt = {},
                               const CancelToken* cancel = nullptr);

//! Same, and reports the alignment error per curvature class (#F face_class, e.g.
//! CurvatureResult::face_class); `constraints` (may be null or empty) override the curvature
//! target on their faces.
FieldResult compute_rosy_field(const TriMesh& m, const TriTopology& t, const MetricResult& metric,
                               const CurvatureShape& shape,
                               const std::vector<CurvatureClass>& face_class,
                               const FieldOptions& opt = {}, const CancelToken* cancel = nullptr,
                               const ProgressCallback& progress = {},
                               const FieldConstraints* constraints = nullptr);

//! Per edge (#E): the boundary edges that the rows of cells should cross at 30° instead of run
//! along. A boundary loop is split into runs where it turns by more than 30°; the longest run of
//! a loop has rows along it, and each next run round the loop the choice (along or across) that
//! continues the previous run's rows through the corner: the sides of a rectangle alternate,
//! since a hexagonal lattice has rows at 0°, 60° and 120° but zigzags of cells at 90°. A loop
//! without such corners (a circle) has rows along it all round.
std::vector<uint8_t> boundary_rows_across(const TriMesh& m, const TriTopology& t);

//! Hard constraints along the feature edges (opt.align_features; `is_feature_edge` is #E, may be
//! empty) and the boundary edges (opt.align_boundary): each face beside such an edge gets the
//! edge's direction (turned by 30° where `rows_across`, #E or empty, says so); a face with two of
//! them keeps the longer edge, and is soft unless both agree modulo 60°, as are the faces at a
//! corner vertex (`is_corner`, #V, may be empty).
FieldConstraints edge_constraints(const TriMesh& m, const TriTopology& t,
                                  const std::vector<uint8_t>& is_feature_edge,
                                  const std::vector<uint8_t>& is_corner, const FieldOptions& opt,
                                  const std::vector<uint8_t>& rows_across = {});

//! Adds the guide curves' bands (opt.guide_curves, guide_radius in m's units, `cell` the cell
//! diameter for a radius of 0) and opt.orientation (where metric.alignment_weight is below a
//! quarter of its mean) to the faces `c` leaves free.
void add_guide_constraints(const TriMesh& m, const MetricResult& metric, const FieldOptions& opt, double cell,
                           FieldConstraints& c);

}  // namespace dupin
