// Stage 5: seamless hexagonal parametrization in lattice coordinates (Nieser et al. 2012,
// Bommes et al. 2009 MIQ), on the abstract curvature shape. docs/method.md "Hexagonal lattice".
//
// Lattice coordinates (a, b): plane point B·(a, b), B = [[1, ½], [0, √3/2]]·h. A 60° rotation
// is R = [[0, −1], [1, 1]]. Hex centers are integer points; hex vertices are (a+⅓, b+⅓) and
// (a+⅔, b+⅔) (+ integers).
//
// Conventions fixed here (extraction relies on them):
// - Chart of face f: the map (q-plane of f) → (a, b) has Jacobian ≈ B⁻¹·Rot(−φ_f), φ_f the
//   combed field angle (FieldResult::angle + branch·π/3): the lattice a-axis (a center-to-center
//   direction) follows the field's representative direction u, so hex edges (30°, 90°, 150°)
//   run along G_u. Orientation preserving: a non-flipped triangle has (a, b) signed area > 0.
// - rotation/translation are stored for EVERY half-edge (both sides of an edge). For a cut edge
//   with half-edges h (face f) and h' (face g): uv_g = R^{k}·uv_f + t with (k, t) =
//   (rotation[h], translation[h]), and (rotation[h'], translation[h']) is the exact inverse:
//   R^{k'} = R^{−k}, t' = −R^{−k}·t. Neither twin is privileged. Uncut interior edges and
//   boundary half-edges store (0, (0, 0)), and there uv_g = uv_f exactly.
// - All uv are dyadic rationals (multiples of 2⁻²⁰ plus integers), so R^k·uv + t evaluated in
//   double precision is exact, and the two sides of every edge agree bit for bit.
// - Singular vertices (index ≠ 0) have integer (a, b) in every chart of their corners.
// - uv[f][i] belongs to corner i of face f, i.e. vertex F[f][i]. Half-edge h = 3f+i runs from
//   corner i to corner i+1; its twin o = 3g+j runs from corner j (= corner i+1 of f) to j+1.
//   So the check is uv[g][(j+1)%3] == R^k uv[f][i] + t and uv[g][j] == R^k uv[f][(i+1)%3] + t
//   (tests/param_test_util.h: count_seam_violations does exactly this).
// - Cut chains end at singular vertices, boundary vertices or branch points of the cut graph;
//   boundary vertices are never singular; boundary edges are never cut (is_cut = 0).
// - Where the field cancelled a ±1/6 dipole (FieldReport::cancelled_dipoles) the combed field has
//   a one-branch twist across that edge; the map stays continuous there (no cut).
//
// Method (param.cpp, cut_graph.cpp, rounding.cpp): dual BFS spanning tree per component, combing
// along it (jumps ≡ 0 mod 6 on tree edges), remaining interior edges pruned from the non-singular
// leaves (the boundary acts as the root). Unknowns: one (a, b) per vertex; each wedge (vertex ×
// side of the cut) is R^K·(vertex value) + Σ M·t_chain with integer matrices; singular vertex
// values and chain translations t are the integer unknowns. Closure around every interior vertex
// gives homogeneous integer constraints, eliminated exactly with ±1 pivots (Euclid otherwise).
// Energy Σ_f A_f |∇(a,b) − B⁻¹Rot(−φ_f)|² on the q-triangles; the continuous unknowns are
// eliminated by one sparse LDLᵀ (Schur complement onto the integers), greedy MIQ rounding on the
// small dense system, one back-substitution, optional stiffening, dyadic snap.
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/option_range.h"
#include "field/field.h"

namespace dupin {

using Mat2i = Eigen::Matrix2i;
using Vec2i = Eigen::Vector2i;

//! R^k for k in ℤ (taken mod 6).
Mat2i lattice_rotation(int k);

struct ParamOptions {
  double hex_size = 0;      //!< hex diameter D (vertex to vertex) where the surface is flat, in
                            //!< normalised units (= q-units there): h = D·√3/2; 0 → target_faces
  int target_faces = 0;     //!< wanted number of hexagons: h = sqrt(q-area / (N·√3/2)); used when
                            //!< hex_size = 0; both 0 → N = 0.4·#triangles
  //! Refuse (OutputTooLarge) when the lattice would hold more cells than this over the q-area,
  //! before any work: extraction time and memory grow with the output, not the input. 0 = no bound.
  long long max_cells = 0;
  double model_scale = 1;   //!< model units per normalised unit (the refusal names hex_size in model units)
  int max_rounding_steps = -1;  //!< cap on greedy rounding iterations (-1 = all integer unknowns)
  bool stiffening = true;   //!< re-solve with stiffened weights to remove flipped triangles
  //! At most this many re-solves (stops at the first that removes no flip). Each re-solves the
  //! map around the flips only, so they are cheap: on a 200k-triangle mesh three took the flips
  //! 117 → 98 → 87 → 59 (a re-solve of the whole map: 117 → 101, then 105).
  int stiffening_iterations = 3;
  double snap = 1.0 / (1 << 20);  //!< dyadic grid for exact seams (must be a power of two)
  //! #F factor on the hex size per face (size guidance): the target Jacobian of face f is divided
  //! by face_size[f] and a cell counts 1 / face_size[f]² of a uniform one; empty = uniform size.
  std::vector<double> face_size;
  //! Bounds on the planned hex diameter hex_size · face_size[f], normalised units (0 = off): the
  //! factors are clamped to them once h is known.
  double max_hex_size = 0, min_hex_size = 0;
  //! The lattice's translation, in lattice steps along a and b ([0, 1) each, snapped to the
  //! dyadic grid), in the components whose translation the method leaves free: those without a
  //! singular vertex or a rotating cut (elsewhere the singularities sit on lattice points). It
  //! moves which cells are cut where, not their size or shape; the lines held by `line_edges`
  //! are the nearest ones to the moved lattice. A layout alternative's free choice
  //! (PipelineOptions::variant); (0, 0) = the gauge's own.
  double lattice_offset_a = 0, lattice_offset_b = 0;
  //! Where singular vertices pin the lattice (no offset is free): ≥ 0 rounds one integer unknown
  //! the other way before the greedy rounding, the rounding_flip-th nearest a half-integer (mod
  //! their number), which moves a singularity or a cut's translation by one lattice step and the
  //! cells around it with it. A layout alternative's choice (PipelineOptions::variant); −1 = the
  //! plain greedy rounding.
  int rounding_flip = -1;
};

//! Valid values of ParamOptions (core/option_range.h), all set by code: the request's hex_size and
//! target_faces are the driver's (pipeline.h, model units), these what it derives from them
//! (max_cells and model_scale too, not checked here).
inline constexpr OptionRange<ParamOptions> kParamOptionRanges[] = {
    {"hex_size", &ParamOptions::hex_size, Range::at_least(0), OptionUse::Internal},
    {"target_faces", &ParamOptions::target_faces, Range::at_least(0), OptionUse::Internal},
    {"max_rounding_steps", &ParamOptions::max_rounding_steps, Range::at_least(-1), OptionUse::Internal},
    {"stiffening_iterations", &ParamOptions::stiffening_iterations, Range::at_least(0), OptionUse::Internal},
    {"snap", &ParamOptions::snap, Range::left_open(0, 1), OptionUse::Internal},
    {"max_hex_size", &ParamOptions::max_hex_size, Range::at_least(0), OptionUse::Internal},
    {"min_hex_size", &ParamOptions::min_hex_size, Range::at_least(0), OptionUse::Internal},
    {"lattice_offset_a", &ParamOptions::lattice_offset_a, Range::half_open(0, 1), OptionUse::Internal},
    {"lattice_offset_b", &ParamOptions::lattice_offset_b, Range::half_open(0, 1), OptionUse::Internal},
    {"rounding_flip", &ParamOptions::rounding_flip, Range::at_least(-1), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<ParamOptions>> option_ranges<ParamOptions>() {
  return kParamOptionRanges;
}
//! Throws InvalidInput for an option outside its range, or a snap that is not a power of two.
void check_options(const ParamOptions& opt, const OptionScope& scope = {"param"});

struct ParamReport {
  double h = 0;                   //!< lattice spacing in q-units (center to center)
  int rounding_iterations = 0;
  int num_integer_unknowns = 0;
  int flipped_triangles = 0;      //!< final uv triangles with signed area ≤ 0 (flipped or collapsed)
  //! Metric distortion per face: σ₁/σ₂ of B·J (J the (q → (a, b)) Jacobian), 1 = similarity;
  //! mean is area-weighted over non-flipped faces with each face capped at 10.
  double max_distortion = 0, mean_distortion = 0;
  double seam_residual = 0;       //!< max over cut edges of |uv_g − (R^k uv_f + t)|; exactly 0
  int num_cut_edges = 0, num_chains = 0, num_singularities = 0;
  int stiffening_iterations = 0;  //!< re-solves spent removing flips
  int stiffened_unknowns = 0;     //!< continuous unknowns the last of them re-solved (all: the whole map)
  double energy_relaxed = 0, energy_rounded = 0;  //!< Σ_f A_f |∇(a,b) − target|², before/after rounding
  int num_line_edges = 0;  //!< edges held on a lattice line (the `line_edges` argument)
  //! With face_size: faces whose factor the hex-size bounds clamped, and the smallest factor
  //! allowed so the cells stay under max_cells (0 when the cap did not bind).
  int size_limited_faces = 0;
  double size_floor = 0;
};

struct ParamResult {
  //! #F per corner lattice coordinates (a, b); values are dyadic rationals (exactly seamless).
  std::vector<std::array<Vec2, 3>> uv;
  //! #3F per half-edge h (face f) with twin h' (face g): for the two shared vertices
  //! uv_g = R^k · uv_f + t with k = rotation[h] ∈ [0,6), t = translation[h] ∈ ℤ².
  //! Identity (0, (0,0)) on uncut interior edges and on boundary half-edges; the twin stores the
  //! inverse transition (see the conventions above).
  std::vector<int> rotation;
  std::vector<Vec2i> translation;
  std::vector<uint8_t> is_cut;        //!< #E 1 on cut-graph edges
  std::vector<Singularity> singularities;  //!< each lands on an integer lattice point
  ParamReport report;
};

//! `line_edges` (#E, may be null): edges held on a line between two rows of cells (a half-integer
//! line of the lattice family they run along; value kRowLine), or on a line through cell centres
//! crossing the rows at 90° (value kZigzagLine: the lattice's rows cross it at 30°), after
//! rounding, by a penalty re-solve — the feature curves and, with boundary alignment, the
//! boundary; the field should already run along them (FieldOptions::align_features /
//! align_boundary).
inline constexpr uint8_t kRowLine = 1, kZigzagLine = 2;
ParamResult compute_seamless_param(const TriMesh& m, const TriTopology& t,
                                   const MetricResult& metric, const CurvatureShape& shape,
                                   const FieldResult& field, const ParamOptions& opt = {},
                                   const CancelToken* cancel = nullptr, const ProgressCallback& progress = {},
                                   const std::vector<uint8_t>* line_edges = nullptr);

}  // namespace dupin
