// Stage 8 driver: options check, warm start (local/global), guided projection to the flatness
// tolerance, optional exact planes, and the report (docs/planarization.md).
#include "planarize/planarize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "measure/measure.h"
#include "planarize/closest.h"
#include "planarize/exact_planes.h"
#include "planarize/guided_projection.h"
#include "planarize/local_global.h"

namespace dupin {
namespace {
using namespace planarize_detail;

// The stage's progress: the warm start, then guided projection up to kProjectionEnd.
constexpr double kWarmShare = 0.1, kProjectionEnd = 0.95;

void validate(const PolyMesh& mesh, const TriMesh& reference, const PlanarizeOptions& opt) {
  check_options(opt);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.V[v].allFinite())
      throw InvalidInput("planarize: vertex " + std::to_string(v) + " has a non-finite coordinate",
                         "vertices[" + std::to_string(v) + "]");
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.F[f].size() < 3)
      throw InvalidInput("planarize: face " + std::to_string(f) + " has fewer than 3 vertices",
                         "faces[" + std::to_string(f) + "]");
    for (int v : mesh.F[f])
      if (v < 0 || v >= mesh.num_vertices())
        throw InvalidInput("planarize: face " + std::to_string(f) + " has vertex index " +
                               std::to_string(v) + " out of range",
                           "faces[" + std::to_string(f) + "]");
  }
  for (size_t i = 0; i < opt.fixed_vertices.size(); ++i) {
    const int v = opt.fixed_vertices[i];
    if (v < 0 || v >= mesh.num_vertices())
      throw InvalidInput("planarize: fixed vertex " + std::to_string(v) + " is out of range [0, " +
                             std::to_string(mesh.num_vertices()) + ")",
                         "planarize.fixed_vertices[" + std::to_string(i) + "]");
  }
  for (int v = 0; v < reference.num_vertices(); ++v)
    if (!reference.V[v].allFinite())
      throw InvalidInput("planarize: reference vertex " + std::to_string(v) + " has a non-finite coordinate",
                         "reference.vertices[" + std::to_string(v) + "]");
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Exact mode asks guided projection for round-off flatness, with regularisers that fade further.
GuidedProjectionOptions projection_options(const PlanarizeOptions& opt, double distance_limit) {
  GuidedProjectionOptions g;
  g.tolerance_absolute = opt.tolerance;
  g.tolerance_relative = opt.tolerance_relative;
  g.max_iterations = opt.projection_iterations;
  g.w_closeness = opt.projection_closeness;
  g.w_fairness = opt.projection_fairness;
  g.distance_limit = distance_limit;
  g.hold_at_distance_limit = opt.hold_at_distance_limit;
  g.snap_boundary = opt.snap_boundary;
  g.use_boundary = opt.w_boundary > 0;
  g.fixed_vertices = opt.fixed_vertices;
  g.feature_vertices = opt.feature_vertices;
  g.max_factor_flops = opt.projection_max_flops;
  if (opt.exact_planes) {
    g.tolerance_absolute = 0;
    g.tolerance_relative = std::min(opt.tolerance_relative, 1e-11);
  }
  return g;
}

// Vertices without a boundary edge that lie on the input boundary (the apex of a boundary sliver
// that reshaping projected onto the rim, say). They stay on it like the boundary's own vertices:
// left free, flattening their faces pushes them off the surface, up to the distance limit.
std::vector<int> interior_vertices_on_boundary(const PolyMesh& mesh, const SurfaceProjector& projector) {
  std::vector<int> out;
  if (!projector.has_boundary()) return out;
  const std::vector<uint8_t> on_edge_boundary = boundary_vertices(mesh);
  const double tol = 1e-9 * mean_edge_length(mesh);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (on_edge_boundary[v]) continue;
    ClosestHint hint;
    if ((projector.closest_on_boundary(mesh.V[v], hint) - mesh.V[v]).norm() <= tol) out.push_back(v);
  }
  return out;
}

// Faces above the tolerance after the stage, worst first.
// `max_relative` receives the largest plane distance over diameter (the same fits).
std::vector<FaceAboveTolerance> faces_above_tolerance(const PolyMesh& mesh, const PlanarizeOptions& opt,
                                                      double& max_relative) {
  std::vector<FaceAboveTolerance> out;
  max_relative = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.F[f].size() < 4) continue;
    const FacePlaneFit fit = fit_face_plane(mesh, f);
    if (fit.diameter > 0) max_relative = std::max(max_relative, fit.max_distance / fit.diameter);
    const double tol = opt.tolerance > 0 ? opt.tolerance : opt.tolerance_relative * fit.diameter;
    if (fit.max_distance > tol) out.push_back({f, fit.max_distance, tol});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.distance / a.tolerance > b.distance / b.tolerance;
  });
  return out;
}

// Guided projection from the warm start in `res` (then exact planes when asked), filling the
// report; falls back on the soft solver alone when the system is over the flop budget.
// Guided projection's share of the stage: by iterations against the cap, or (usually sooner) by
// how far the worst face has come, in log scale, from where it started to its tolerance.
std::function<void(int, double)> projection_progress(StageProgress& progress, const PlanarizeOptions& opt) {
  return [&progress, &opt, first = 0.0](int iteration, double worst) mutable {
    if (first == 0) first = std::max(worst, 1.0 + 1e-9);
    const double by_iterations = double(iteration) / std::max(1, opt.projection_iterations);
    const double by_flatness = worst <= 1 ? 1.0 : std::log(first / worst) / std::log(first);
    progress(kWarmShare, kProjectionEnd, std::max(by_iterations, by_flatness));
  };
}

// The input's closest points on the reference and its largest distance from it.
struct InputOnSurface {
  std::vector<ClosestHint> hints;
  double distance = 0;
};

// `hints`: the warm start's closest points, left at the result's.
void project_flat(PlanarizeResult& res, const PolyMesh& input, const InputOnSurface& on_surface,
                  std::vector<ClosestHint>& hints, const SurfaceProjector& projector,
                  const PlanarizeOptions& opt, const CancelToken* cancel, StageProgress& progress) {
  const double input_distance = on_surface.distance;
  const auto t1 = std::chrono::steady_clock::now();
  // The soft solver's limit, and never less than where the input already stands.
  const double distance_limit = std::max(
      {opt.max_surface_distance, opt.max_surface_distance_edge_fraction * mean_edge_length(input), input_distance});
  FacePlanes planes;
  const auto gp = guided_projection(res.mesh, projector, projection_options(opt, distance_limit), cancel, &planes,
                                    projection_progress(progress, opt), &hints);
  if (gp.too_large) {
    std::ostringstream w;
    w << "planarize: guided projection skipped: one factorisation would take " << gp.factor_flops
      << " flops (budget projection_max_flops " << opt.projection_max_flops
      << "); the soft local/global solver's result is returned, not flat to the tolerance";
    PlanarizeReport warm = std::move(res.report);
    std::vector<ClosestHint> input_hints = on_surface.hints;
    res = planarize_local_global(input, projector, opt, opt.max_iterations, cancel,
                                 [&](double f) { progress(kWarmShare, kProjectionEnd, f); }, &input_hints);
    res.report.warnings.insert(res.report.warnings.begin(), w.str());
    res.report.solver = warm.solver;
    res.report.max_relative_distance_before = warm.max_relative_distance_before;
    res.report.seconds_warm_start = warm.seconds_warm_start;
    res.report.projection_too_large = true;
    return;
  }
  auto& rep = res.report;
  rep.projection_iterations = gp.iterations;
  rep.projection_factorizations = gp.factorizations;
  rep.seconds_linear_solve = gp.seconds_factorize;
  rep.relative_distance_history = gp.max_relative_history;
  rep.stopped_by_distance = rep.stopped_by_distance || gp.stopped_by_distance;
  rep.held_vertices = std::max(rep.held_vertices, gp.held_vertices);
  if (gp.stopped_by_distance && !opt.hold_at_distance_limit) {
    std::ostringstream w;
    w << "planarize: guided projection stopped after " << gp.iterations << " iterations because going on "
      << "would move vertices farther than " << distance_limit << " from the input surface";
    rep.warnings.push_back(w.str());
  }
  if (opt.exact_planes) {
    const auto ex = snap_to_face_planes(res.mesh, planes, opt.exact_min_angle, 0.5 * mean_edge_length(res.mesh),
                                        opt.fixed_vertices);
    rep.exact_vertices = ex.moved;
    rep.exact_ill_conditioned = ex.ill_conditioned;
    rep.exact_over_determined = ex.over_determined;
    rep.exact_max_move = ex.max_move;
  }
  rep.seconds_projection = seconds_since(t1);
  res.planarity_after.clear();
  double mx = 0, mean = 0;
  for (int f = 0; f < res.mesh.num_faces(); ++f) {
    const double p = res.mesh.F[f].size() < 4 ? 0.0 : paper_planarity_percent(res.mesh, f);
    res.planarity_after.push_back(p);
    mx = std::max(mx, p);
    mean += p / std::max(1, res.mesh.num_faces());
  }
  rep.max_planarity_after = mx;
  rep.mean_planarity_after = mean;
  rep.max_surface_distance = projector.max_distance_to_surface(res.mesh.V, hints);
}

}  // namespace

PlanarizeResult planarize(const PolyMesh& mesh, const TriMesh& reference, const PlanarizeOptions& opt_in,
                          const CancelToken* cancel, const ProgressCallback& progress_callback) {
  StageProgress progress(progress_callback, "planarize");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  validate(mesh, reference, opt_in);
  const SurfaceProjector projector(reference, opt_in.feature_segments);
  PlanarizeOptions opt_on_rim;
  const std::vector<int> on_rim = interior_vertices_on_boundary(mesh, projector);
  if (!on_rim.empty()) {
    opt_on_rim = opt_in;
    opt_on_rim.feature_vertices.insert(opt_on_rim.feature_vertices.end(), on_rim.begin(), on_rim.end());
  }
  const PlanarizeOptions& opt = on_rim.empty() ? opt_in : opt_on_rim;
  const bool soft_only = opt.solver == PlanarizeSolver::LocalGlobal;
  // Without holding, guided projection can only undo steps that leave the distance limit, so it
  // starts from the soft solver's own compromise there (and never ends worse than it).
  const int warm_iterations =
      soft_only || !opt.hold_at_distance_limit ? opt.max_iterations : opt.warm_start_iterations;
  const double warm_end = soft_only ? kProjectionEnd : kWarmShare;
  // One exact closest-point pass over the input; both solvers then walk from its answers.
  InputOnSurface on_surface;
  on_surface.distance = projector.max_distance_to_surface(mesh.V, on_surface.hints);
  std::vector<ClosestHint> hints = on_surface.hints;
  // A warm start hands over to guided projection after a few steps: its strict phase (another
  // factorisation for the last step or two) would not pay off.
  PlanarizeOptions warm_opt = opt;
  if (!soft_only && opt.hold_at_distance_limit) warm_opt.strict_phase = false;
  PlanarizeResult res = planarize_local_global(mesh, projector, warm_opt, warm_iterations, cancel,
                                               [&](double f) { progress(0.0, warm_end, f); }, &hints, soft_only);
  auto& rep = res.report;
  rep.solver = opt.solver;
  rep.max_relative_distance_before = max_relative_plane_distance(mesh);
  rep.seconds_warm_start = seconds_since(t0);

  progress(warm_end);
  if (!soft_only) project_flat(res, mesh, on_surface, hints, projector, opt, cancel, progress);
  rep.above_tolerance = faces_above_tolerance(res.mesh, opt, rep.max_relative_distance_after);
  rep.within_tolerance = rep.above_tolerance.empty();
  if (!soft_only && !rep.projection_too_large) rep.reached_target = rep.within_tolerance;
  rep.cpu_seconds = thread_cpu_seconds() - cpu0;
  rep.seconds = seconds_since(t0);
  return res;
}

}  // namespace dupin
