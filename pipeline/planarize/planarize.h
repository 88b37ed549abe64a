// Stage 8: planarization (docs/planarization.md). Flatness is a hard constraint: guided
// projection (Tang et al. 2014; guided_projection.h) makes every face flat to a tolerance in the
// user's terms, the largest vertex distance to the face's plane (what Rhino's IsPlanar(tol)
// checks), while closeness to the input surface and fairness only choose among flat solutions.
// A few iterations of the soft local/global solver (ShapeUp, Bouaziz 2012; local_global.h) are
// its warm start; with solver = local_global that soft solver is the whole stage, as before:
//   w_p Σ_groups Σ_{v∈g} |(x_v − x̄_g) − (p_v − p̄_g)|²   p: projection onto g's best-fit plane
//   + w_c Σ_v |x_v − c_v|²                              c_v: closest point on the input surface
//   + w_f Σ_v |(L X)_v − (L X₀)_v|²                     L: uniform Laplacian, X₀ the input
//   + w_b Σ_{boundary v} |x_v − b_v|²                   b_v: closest point on the input boundary
// (groups: the faces, or every run of 4 consecutive vertices with QuadRuns), stopped at the
// paper's 1 % measure, with a strict phase when the soft weights stall above it.
// Faces that do not fit the local curvature (convex hexagons on a saddle) only become flat far
// from the surface; the distance limit holds their vertices on it, and any face still above the
// tolerance is reported by index. `exact_planes` then puts every well-conditioned vertex on the
// intersection of its faces' planes, so those faces are flat to round-off.
#pragma once
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "core/option_range.h"

namespace dupin {

enum class PlanarizeMethod : uint8_t { Plane = 0, QuadRuns = 1 };
enum class PlanarizeSolver : uint8_t { GuidedProjection = 0, LocalGlobal = 1 };

struct PlanarizeOptions {
  PlanarizeSolver solver = PlanarizeSolver::GuidedProjection;  //!< hard flatness, or the soft solver alone
  //! Flatness tolerance: the largest distance of a face's vertex from the face's plane, in the
  //! stage's working units (the driver converts model units). > 0 replaces the relative one.
  double tolerance = 0;
  double tolerance_relative = 1e-4;  //!< ... else this fraction of each face's diameter (0.1 mm on a 1 m panel)
  bool exact_planes = false;  //!< after convergence, vertices onto the intersection of their faces' planes
  //! exact_planes: a vertex is put on its planes' intersection only if the normals are well apart:
  //! the smallest singular value of the stacked unit normals is at least sin(this), in degrees.
  double exact_min_angle = 1.0;
  int warm_start_iterations = 8;  //!< local/global steps before guided projection (0: none)
  //! Budget of one guided-projection factorisation (flops, predicted by the symbolic analysis;
  //! reached near 1M input triangles). Above it the stage runs the soft solver alone and warns:
  //! a bounded request beats a flat one that takes minutes. An 800k-triangle mesh needs 7e10:
  //! guided projection took 16.5 s there (17 factorisations, one core) and was flat to the
  //! tolerance, where the soft solver alone took 72 s and left 90 % of the faces above it.
  double projection_max_flops = 1.2e11;
  int projection_iterations = 60;  //!< cap on guided-projection (Gauss–Newton) iterations
  double projection_closeness = 1e-4;  //!< guided projection: penalty on a step across the surface (constraints weigh 1)
  double projection_fairness = 1e-5;   //!< guided projection: penalty on any step
  PlanarizeMethod method = PlanarizeMethod::Plane;  //!< per-face best-fit plane (default) or Liu 2006 4-runs
  // Soft (local/global) solver: its targets, weights and phases.
  double target_planarity = 1.0;  //!< stop when every face's paper planarity (%) is below this
  double target_mean_planarity = 0.1;  //!< ... and the mean over faces (%) is below this
  int max_iterations = 1000;      //!< cap on local/global iterations (all phases); stagnation usually stops far earlier
  double stagnation = 1e-4;       //!< stop when the energy falls by less than this fraction per iteration
  double w_planarity = 1.0;       //!< weight of the planarity projection
  double w_closeness = 0.1;       //!< weight of attraction to the closest point on the input surface
  double w_fairness = 0.01;       //!< weight of the Laplacian fairness term
  double w_boundary = 1.0;        //!< weight keeping boundary vertices on the input boundary polyline
  bool strict_phase = true;       //!< if the soft phase stalls above target, refactorise with w_p, w_b × strict_factor
  double strict_factor = 100.0;   //!< planarity/boundary weight multiplier of the strict phase
  double strict_closeness_factor = 30.0;  //!< closeness multiplier of the strict phase: mostly the
                                          //!< fairness gives way, closeness stays strong so vertices do not drift
  int soft_window = 4;            //!< soft phase ends when max planarity fell by < soft_progress over this many iterations
  double soft_progress = 0.05;    //!< relative progress over `soft_window` iterations below which the soft phase ends
  double max_surface_distance = 0.005;  //!< no vertex ends farther than this from the input surface
                                        //!< (normalised units: 0.5 % of the diagonal)
  //! ... or than this fraction of the mean edge length, if larger: a planar panel on a curved
  //! surface stands off it by about edge²·κ/2, so big panels need room to become flat.
  double max_surface_distance_edge_fraction = 0.15;
  //! A vertex a step would take beyond the distance limit is pulled back onto it (a projection,
  //! like the boundary snap) while the others go on; false: stop at the last iterate within it.
  bool hold_at_distance_limit = true;
  int anderson_depth = 5;         //!< Anderson acceleration history (0: plain local/global)
  bool snap_boundary = true;      //!< project boundary vertices onto the input boundary polyline after every step
  std::vector<int> fixed_vertices;  //!< vertices that must not move
  //! Vertices on a feature curve of the input: kept on the feature polylines (as boundary
  //! vertices on the boundary), which are `feature_segments` (vertex pairs of the reference).
  std::vector<int> feature_vertices;
  std::vector<std::array<int, 2>> feature_segments;
};

//! Valid values of PlanarizeOptions (core/option_range.h), by request-parameter name. The bounds
//! of planarity_tolerance hold in model units (the request) and in working units (the stage).
inline constexpr OptionRange<PlanarizeOptions> kPlanarizeOptionRanges[] = {
    {"planarity_tolerance", &PlanarizeOptions::tolerance, Range::closed(0, 1e12)},
    {"planarity_tolerance_relative", &PlanarizeOptions::tolerance_relative, Range::closed(1e-12, 0.1)},
    {"exact_min_angle", &PlanarizeOptions::exact_min_angle, Range::closed(0.01, 45)},
    {"warm_start_iterations", &PlanarizeOptions::warm_start_iterations, Range::closed(0, 100000)},
    {"projection_max_flops", &PlanarizeOptions::projection_max_flops, Range::at_least(0), OptionUse::Internal},
    {"projection_iterations", &PlanarizeOptions::projection_iterations, Range::closed(0, 10000)},
    {"projection_closeness", &PlanarizeOptions::projection_closeness, Range::above(0), OptionUse::Internal},
    {"projection_fairness", &PlanarizeOptions::projection_fairness, Range::at_least(0), OptionUse::Internal},
    {"planarity_target", &PlanarizeOptions::target_planarity, Range::closed(0.001, 100)},
    {"target_mean_planarity", &PlanarizeOptions::target_mean_planarity, Range::above(0), OptionUse::Internal},
    {"planarize_iterations", &PlanarizeOptions::max_iterations, Range::closed(0, 100000)},
    {"stagnation", &PlanarizeOptions::stagnation, Range::at_least(0), OptionUse::Internal},
    {"w_planarity", &PlanarizeOptions::w_planarity, Range::above(0), OptionUse::Internal},
    {"closeness_weight", &PlanarizeOptions::w_closeness, Range::closed(0, 1e6)},
    {"fairness_weight", &PlanarizeOptions::w_fairness, Range::closed(0, 1e6)},
    {"w_boundary", &PlanarizeOptions::w_boundary, Range::at_least(0), OptionUse::Internal},
    {"strict_factor", &PlanarizeOptions::strict_factor, Range::at_least(1), OptionUse::Internal},
    {"strict_closeness_factor", &PlanarizeOptions::strict_closeness_factor, Range::above(0), OptionUse::Internal},
    {"soft_window", &PlanarizeOptions::soft_window, Range::at_least(1), OptionUse::Internal},
    {"soft_progress", &PlanarizeOptions::soft_progress, Range::at_least(0), OptionUse::Internal},
    {"surface_distance_limit", &PlanarizeOptions::max_surface_distance, Range::closed(1e-6, 1)},
    {"max_surface_distance_edge_fraction", &PlanarizeOptions::max_surface_distance_edge_fraction, Range::at_least(0), OptionUse::Internal},
    {"anderson_depth", &PlanarizeOptions::anderson_depth, Range::at_least(0), OptionUse::Internal},
};
template <>
constexpr std::span<const OptionRange<PlanarizeOptions>> option_ranges<PlanarizeOptions>() {
  return kPlanarizeOptionRanges;
}
//! Throws InvalidInput for an option outside its range, or closeness_weight = 0 with no fixed vertex
//! (the system would be singular). Fixed-vertex indices are checked against the mesh by planarize().
void check_options(const PlanarizeOptions& opt, const OptionScope& scope = {"planarize"});

//! A face above the flatness tolerance after the stage: index and plane distance (working units).
struct FaceAboveTolerance {
  int face = 0;
  double distance = 0;
  double tolerance = 0;
};

struct PlanarizeReport {
  PlanarizeSolver solver = PlanarizeSolver::GuidedProjection;
  int projection_iterations = 0;  //!< guided-projection (Gauss–Newton) steps
  int projection_factorizations = 0;  //!< sparse Cholesky factorisations (CHOLMOD) of those steps
  double seconds_linear_solve = 0;    //!< of seconds_projection: factorisations and solves
  double max_relative_distance_before = 0;  //!< max over faces of plane distance / diameter
  double max_relative_distance_after = 0;
  std::vector<double> relative_distance_history;  //!< the same, after each guided-projection step
  std::vector<FaceAboveTolerance> above_tolerance;  //!< faces the tolerance could not be met on
  bool within_tolerance = false;  //!< every face within the flatness tolerance
  bool projection_too_large = false;  //!< guided projection skipped (projection_max_flops), soft solver used
  //! exact_planes: vertices put on their planes' intersection; left where they were because
  //! their faces' normals are too close (flat regions) or because they have more than three
  //! faces (the planes need not meet in one point).
  int exact_vertices = 0, exact_ill_conditioned = 0, exact_over_determined = 0;
  double exact_max_move = 0;  //!< largest vertex move of that step (working units)
  double seconds_warm_start = 0, seconds_projection = 0;
  int iterations = 0;             //!< local/global global steps (back-substitutions), all phases
  int strict_iterations = 0;      //!< of which in the strict phase
  int factorizations = 0;         //!< 1, or 2 when the strict phase ran
  int anderson_rejections = 0;    //!< accelerated steps that raised the energy and were undone
  double energy = 0;              //!< final energy with the options' (soft) weights
  double energy_before = 0;       //!< same energy at the input positions
  double max_planarity_before = 0, max_planarity_after = 0;    //!< paper planarity, percent
  double mean_planarity_before = 0, mean_planarity_after = 0;
  double max_surface_distance = 0;   //!< max vertex distance to the input surface (normalised units)
  double seconds = 0;                //!< wall time of the whole stage
  double cpu_seconds = 0;            //!< CPU time of the calling thread (robust on a loaded machine)
  bool reached_target = false;       //!< every face below target_planarity (the mean target is a wish)
  bool stopped_by_distance = false;  //!< the distance limit held vertices back or stopped the solver
  int held_vertices = 0;             //!< most vertices held on the distance limit in one step
  std::vector<double> max_history, mean_history;  //!< planarity (%) at the start and after each iteration
  std::vector<std::string> warnings;
};

struct PlanarizeResult {
  PolyMesh mesh;
  std::vector<double> planarity_before, planarity_after;  //!< #F paper planarity, percent
  PlanarizeReport report;
};

//! `reference` is the (normalised) input surface; boundary vertices of `mesh` (on edges used by
//! one face) are kept on reference's boundary (triangle edges without a twin). Throws
//! InvalidInput for bad indices or options, SolverError if the system cannot be factorised,
//! Cancelled when `cancel` fires.
PlanarizeResult planarize(const PolyMesh& mesh, const TriMesh& reference,
                          const PlanarizeOptions& opt = {}, const CancelToken* cancel = nullptr,
                          const ProgressCallback& progress = {});

}  // namespace dupin
