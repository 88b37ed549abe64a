// Hard-constraint planarization by guided projection (Tang, Sun, Gomes, Wallner, Pottmann 2014,
// "Form-finding with polyhedral meshes made simple"), the core of stage 8.
//
// Unknowns: every free vertex x_v and, per face f with four or more vertices, a plane (n_f, d_f)
// written about a reference point o_f (the face's centroid at the iteration's start):
//   c_fv = n_f·(x_v − o_f) − d_f = 0   for every vertex v of f     (flatness, bilinear)
//   n_f·n_f − 1 = 0                                                (unit normal, quadratic)
// The unit normal is kept by construction: a step turns n_f in its tangent plane (two unknowns)
// and normalises it, so a face has three unknowns and no constraint row for it.
// Each iteration is one Gauss–Newton step on the constraints linearised at the current iterate,
// regularised by penalties on the step δ only, which choose among the constraints' solutions
// without moving where the iteration converges (quadratically, near a solution):
//   across    w_c² Σ_v (ν_v·δx_v)²        ν_v the input's normal at v's closest point: sliding
//                                          along the surface is cheap, leaving it is not
//   fairness  w_f² Σ_v |δx_v|²
//   boundary  w_b² Σ |P_t (x_v + δx_v − b_v)|²   b_v on the input boundary, P_t ⊥ its tangent
//   damping   ε² |δ|²
// Closeness to the input comes from the warm start and the distance limit (vertices beyond it
// are held on it and weigh more). Once most faces are flat, only the neighbourhoods of the
// others keep moving, so later steps factorise small systems. All unknowns are measured in
// mean edge lengths, which keeps the normal equations well scaled at any model size.
#pragma once
#include <vector>

#include "core/cancel.h"
#include "core/mesh.h"
#include "planarize/closest.h"

namespace dupin::planarize_detail {

struct GuidedProjectionOptions {
  //! Per-face tolerance on the largest vertex distance to the best-fit plane: absolute (the
  //! working units) when > 0, else `tolerance_relative` × the face's diameter.
  double tolerance_absolute = 0;
  double tolerance_relative = 1e-4;
  int max_iterations = 60;
  double w_closeness = 1e-4;  //!< penalty on motion across the surface (constraint rows weigh 1)
  double w_fairness = 1e-5;   //!< penalty on any motion
  double w_boundary = 1.0;    //!< boundary vertices on the input boundary's tangent line
  double damping = 1e-5;      //!< ε, Levenberg–Marquardt style (1e-3 slowed convergence to linear)
  double distance_limit = 1e30;   //!< no vertex farther from the input (working units)
  bool hold_at_distance_limit = true;  //!< pull such vertices back onto the limit and weigh them more
  bool snap_boundary = true;           //!< boundary vertices onto the input boundary after each step
  bool use_boundary = true;            //!< keep boundary vertices on the input boundary at all
  std::vector<int> fixed_vertices;
  std::vector<int> feature_vertices;  //!< kept on the projector's polylines, as boundary vertices
  //! Flop budget of one factorisation (the analysis predicts it); above it the solver stops
  //! before its first step and says so (too_large). 0: no limit.
  double max_factor_flops = 0;
};

struct GuidedProjectionReport {
  int iterations = 0;
  int factorizations = 0;
  bool converged = false;            //!< every face within its tolerance
  bool too_large = false;            //!< not run: one factorisation would cost more than the budget
  double factor_flops = 0;           //!< predicted flops of one factorisation
  bool stopped_by_distance = false;  //!< some vertex was held on the distance limit
  int held_vertices = 0;             //!< most vertices held in one iteration
  double max_relative_before = 0;    //!< max over faces of plane distance / diameter
  double max_relative_after = 0;
  int faces_above_tolerance = 0;
  std::vector<double> max_relative_history;  //!< after each iteration (index 0: start)
  double seconds_factorize = 0, seconds_closest = 0, seconds_assemble = 0;
};

//! The planes the solver converged to (n·x = offset), one per face; unit normals. Faces with
//! fewer than four vertices get the plane through their vertices.
struct FacePlanes {
  std::vector<Vec3> normal;
  std::vector<double> offset;
};

//! Per vertex: 1 when it ends an edge that only one face uses (the polygon mesh's boundary).
std::vector<uint8_t> boundary_vertices(const PolyMesh& mesh);

//! Largest plane distance over diameter among the faces of `mesh` (the stage's flatness figure).
double max_relative_plane_distance(const PolyMesh& mesh);

//! Moves the vertices of `mesh` (in place) until every face is flat to its tolerance or no
//! progress is made. `projector` is built on the input surface. Throws SolverError if the
//! system cannot be factorised, Cancelled when `cancel` fires. `on_iteration` (may be empty)
//! hears each step's number and worst face's plane distance over its tolerance.
//! `surface_hints` (may be null): the vertices' closest-point hints, used when there is one per
//! vertex and left at the result's closest points.
GuidedProjectionReport guided_projection(PolyMesh& mesh, const SurfaceProjector& projector,
                                         const GuidedProjectionOptions& opt, const CancelToken* cancel,
                                         FacePlanes* planes = nullptr,
                                         const std::function<void(int iteration, double worst)>& on_iteration = {},
                                         std::vector<ClosestHint>* surface_hints = nullptr);

}  // namespace dupin::planarize_detail
