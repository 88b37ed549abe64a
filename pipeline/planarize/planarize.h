// Stage 8: fast planarization (design notes "Planarization"): local/global solver with a constant
// system matrix factorised once (ShapeUp, Bouaziz 2012), closeness to the input surface via a
// CGAL AABB tree, fairness, boundary vertices kept on the input boundary. Also Liu 2006's
// quad-run planarity variant.
//
// Energy over the vertex positions X (#V by 3), all terms quadratic in X once the local step has
// fixed its targets, so the global matrix never changes within a phase:
//   w_p Σ_groups Σ_{v∈g} |(x_v − x̄_g) − (p_v − p̄_g)|²   p: projection onto g's best-fit plane
//   + w_c Σ_v |x_v − c_v|²                              c_v: closest point on the input surface
//   + w_f Σ_v |(L X)_v − (L X₀)_v|²                     L: uniform Laplacian, X₀ the input
//   + w_b Σ_{boundary v} |x_v − b_v|²                   b_v: closest point on the input boundary
// Groups are the faces (Plane) or every run of 4 consecutive vertices of every face (QuadRuns).
// Fixed vertices are eliminated (hard). The fairness target L X₀ keeps each vertex where it sat
// relative to its neighbours, so it neither shrinks the mesh nor distorts regular hexagons.
// If the soft phase stalls above the target, a "strict" phase multiplies w_p and w_b by
// `strict_factor` and w_c by `strict_closeness_factor` (one more factorisation, same pattern) so
// planar faces win over fairness while closeness still holds the vertices on the surface.
// Per iteration: local step (PCA planes, closest points), one back-substitution for all three
// coordinates, Anderson extrapolation (undone when it raises the energy), projection of the
// boundary vertices onto the boundary polyline (hard by projection; w_b damps motion across it).
// Faces that do not fit the local curvature (convex hexagons on a saddle) only become planar far
// from the surface; the max_surface_distance limit holds their vertices on it (or, with
// hold_at_distance_limit off, stops the solver there and warns).
#pragma once
#include <string>
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"

namespace dupin {

enum class PlanarizeMethod : uint8_t { Plane = 0, QuadRuns = 1 };

struct PlanarizeOptions {
  PlanarizeMethod method = PlanarizeMethod::Plane;  //!< per-face best-fit plane (default) or Liu 2006 4-runs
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
};

struct PlanarizeReport {
  int iterations = 0;             //!< global steps (back-substitutions), all phases
  int strict_iterations = 0;      //!< of which in the strict phase
  int factorizations = 0;         //!< 1, or 2 when the strict phase ran
  int anderson_rejections = 0;    //!< accelerated steps that raised the energy and were undone
  double energy = 0;              //!< final energy with the options' (soft) weights
  double energy_before = 0;       //!< same energy at the input positions
  double max_planarity_before = 0, max_planarity_after = 0;    //!< paper planarity, percent
  double mean_planarity_before = 0, mean_planarity_after = 0;
  double max_surface_distance = 0;   //!< max vertex distance to the input surface (normalised units)
  double max_boundary_distance = 0;  //!< max boundary-vertex distance to the input boundary polyline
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
                          const PlanarizeOptions& opt = {}, const CancelToken* cancel = nullptr);

}  // namespace dupin
