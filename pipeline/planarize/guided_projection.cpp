// Guided projection (Tang et al. 2014): Gauss–Newton on the linearised flatness constraints,
// regularised by penalties on the step; see guided_projection.h for the energy.
#include "planarize/guided_projection.h"

#include <memory>
#include "planarize/normal_equations.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/parallel.h"
#include "measure/measure.h"

namespace dupin::planarize_detail {
namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Vertices or faces per chunk of the parallel loops.
constexpr int kItemsPerChunk = 512;

class GaussNewton {
 public:
  GaussNewton(PolyMesh& mesh, const SurfaceProjector& projector, const GuidedProjectionOptions& opt)
      : mesh_(mesh), projector_(projector), opt_(opt) {
    const int nv = mesh.num_vertices();
    h_ = mean_edge_length(mesh);
    if (!(h_ > 0)) h_ = 1;
    user_fixed_.assign(nv, 0);
    for (int v : opt.fixed_vertices) user_fixed_.at(size_t(v)) = 1;
    build_boundary();
    boost_.assign(nv, 1.0);
    surface_hint_.assign(nv, {});
    boundary_hint_.assign(nv, {});
    const Vec3 nowhere = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    surface_hint_at_.assign(nv, nowhere);
    boundary_hint_at_.assign(nv, nowhere);
    normal_.assign(mesh.num_faces(), Vec3::UnitZ());
    origin_.assign(mesh.num_faces(), Vec3::Zero());
    offset_.assign(mesh.num_faces(), 0.0);
    col_of_face_.assign(mesh.num_faces(), -1);
    has_plane_.assign(mesh.num_faces(), 0);
    select_unknowns(nullptr);
  }

  //! The unknowns of the next steps: the vertices marked in `moving` (all when null) that are
  //! not fixed, and the plane of every face with such a vertex; other vertices stay put. A face
  //! entering the system starts from its best-fit plane; a new system is analysed anew.
  void select_unknowns(const std::vector<uint8_t>* moving) {
    const int nv = mesh_.num_vertices();
    col_of_vertex_.assign(nv, -1);
    int cols = 0;
    for (int v = 0; v < nv; ++v)
      if (!user_fixed_[v] && (!moving || (*moving)[v])) col_of_vertex_[v] = cols, cols += 3;
    const int vertex_cols = cols;
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      const bool was_in = col_of_face_[f] >= 0;
      col_of_face_[f] = -1;
      if (mesh_.F[f].size() < 4) continue;
      bool moves = false;
      for (int v : mesh_.F[f]) moves = moves || col_of_vertex_[v] >= 0;
      if (!moves) continue;
      col_of_face_[f] = cols, cols += 3;  // n_f's turn in its tangent plane (2), d_f (1)
      if (!was_in) fit_plane(f);
      has_plane_[f] = 1;
    }
    num_unknowns_ = cols;
    // No row holds two vertices: their blocks are eliminated, and the planes' system factorised.
    equations_ = std::make_unique<NormalEquations>(cols, opt_.max_factor_flops, vertex_cols);
  }

  int factorizations() const { return factorizations_; }
  std::vector<ClosestHint>& surface_hints() { return surface_hint_; }
  double factor_flops() const { return factor_flops_; }

  bool has_unknowns() const { return num_unknowns_ > 0; }

  //! One Gauss–Newton step; updates vertices and planes.
  void step(GuidedProjectionReport& rep) {
    auto t0 = Clock::now();
    query_closest();
    rep.seconds_closest += seconds_since(t0);
    t0 = Clock::now();
    assemble();
    rep.seconds_assemble += seconds_since(t0);
    t0 = Clock::now();
    const Eigen::VectorXd delta = equations_->solve(rows_, opt_.damping);
    ++factorizations_;
    factor_flops_ = std::max(factor_flops_, equations_->stats().flops_per_factorization);
    rep.seconds_factorize += seconds_since(t0);
    if (!delta.allFinite()) throw SolverError("planarize: the guided-projection step is not finite");
    apply(delta);
  }

  //! Boundary vertices back onto the input boundary polyline.
  void snap_boundary() {
    if (!use_boundary_) return;
    for (int v = 0; v < mesh_.num_vertices(); ++v)
      if (is_boundary_[v] && col_of_vertex_[v] >= 0)
        boundary_hint_at_[v] = mesh_.V[v] = projector_.closest_on_boundary(mesh_.V[v], boundary_hint_[v]);
  }

  //! Vertices beyond `limit` from the input go back onto that offset and weigh more from now on;
  //! returns how many moved.
  int hold_within(double limit) {
    return count_in_parallel(mesh_.num_vertices(), [&](int v) {
      if (col_of_vertex_[v] < 0) return false;
      const Vec3 x = mesh_.V[v];
      if (within(x, v, limit)) return false;
      const Vec3 cp = projector_.closest_on_surface(x, surface_hint_[v], true);
      const double d = (x - cp).norm();
      if (d <= limit) return false;
      mesh_.V[v] = cp + (x - cp) * (limit / d);
      boost_[v] = std::min(boost_[v] * 4.0, 1e4);
      return true;
    });
  }

  //! Vertices beyond `limit` from the input weigh more from now on (they stay where they are);
  //! returns how many there are.
  int boost_beyond(double limit) {
    return count_in_parallel(mesh_.num_vertices(), [&](int v) {
      if (col_of_vertex_[v] < 0 || within(mesh_.V[v], v, limit)) return false;
      const Vec3 cp = projector_.closest_on_surface(mesh_.V[v], surface_hint_[v], true);
      if ((mesh_.V[v] - cp).norm() <= limit) return false;
      boost_[v] = std::min(boost_[v] * 4.0, 1e4);
      return true;
    });
  }

  //! Refits the faces that can have moved since the last call (those of the system; all of
  //! them when `all`): per face its largest vertex distance to the best-fit plane over its
  //! tolerance (≤ 1 passes) and over its diameter. Returns the worst ratio; `ratio` (may be
  //! null) receives every face's.
  double worst_ratio(double tol_abs, double tol_rel, std::vector<double>* ratio = nullptr, bool all = false) {
    const int nf = mesh_.num_faces();
    if (int(ratio_.size()) != nf) ratio_.assign(nf, 0.0), relative_.assign(nf, 0.0), paper_.assign(nf, 0.0), all = true;
    if (int(paper_stale_.size()) != nf) paper_stale_.assign(nf, 1);
    parallel_for(nf, kItemsPerChunk, [&](int, int begin, int end) {
      for (int f = begin; f < end; ++f) {
        if (mesh_.F[f].size() < 4 || !(all || col_of_face_[f] >= 0)) continue;
        const FacePlaneFit fit = fit_face_plane(mesh_, f);
        const double tol = tol_abs > 0 ? tol_abs : tol_rel * fit.diameter;
        ratio_[f] = tol > 0 ? fit.max_distance / tol : (fit.max_distance > 0 ? 1e30 : 0.0);
        relative_[f] = fit.diameter > 0 ? fit.max_distance / fit.diameter : 0.0;
        paper_stale_[f] = 1;
      }
    });
    double worst = 0;
    for (int f = 0; f < nf; ++f)
      if (mesh_.F[f].size() >= 4) worst = std::max(worst, ratio_[f]);
    if (ratio) *ratio = ratio_;
    return worst;
  }

  //! Per face: how far it is from done, ≤ 1 when done: its `ratio` (from worst_ratio) over
  //! `margin`, or its paper planarity (percent) over `paper_margin`, whichever is larger. The
  //! paper measure divides by a diagonal, so a nearly degenerate boundary cell can be flat to
  //! the tolerance and still score high; such a face takes another (cheap, local) step. While
  //! some face is above `margin` (worst ratio `worst`) only the ratios count, and the paper
  //! measure of the faces that moved is left to be computed when it does.
  double worst_excess(const std::vector<double>& ratio, double worst, double margin, double paper_margin,
                      std::vector<double>& excess) {
    excess = ratio;
    double most = 0;
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      if (mesh_.F[f].size() < 4) continue;
      excess[f] = ratio[f] / margin;
      if (worst <= margin) {
        if (paper_stale_[f]) paper_[f] = paper_planarity_percent(mesh_, f), paper_stale_[f] = 0;
        excess[f] = std::max(excess[f], paper_[f] / paper_margin);
      }
      most = std::max(most, excess[f]);
    }
    return most;
  }

  //! Largest plane distance over diameter, as of the last worst_ratio.
  double max_relative() const { return relative_.empty() ? 0.0 : *std::max_element(relative_.begin(), relative_.end()); }

  void planes(FacePlanes& out) const {
    out.normal.assign(mesh_.num_faces(), Vec3::UnitZ());
    out.offset.assign(mesh_.num_faces(), 0.0);
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      if (has_plane_[f]) {  // if out of the system since, its vertices have not moved
        out.normal[f] = normal_[f];
        out.offset[f] = offset_[f] + normal_[f].dot(origin_[f]);
      } else {
        const FacePlaneFit fit = fit_face_plane(mesh_, f);
        out.normal[f] = fit.normal;
        out.offset[f] = fit.normal.dot(fit.centroid);
      }
    }
  }

 private:
  // Whether x is within `limit` of the input, judged by the walk from v's last closest point:
  // that finds a point of the surface, so the exact distance is never larger (only a vertex
  // that the walk puts beyond the limit needs the exact query). The walk's answer becomes v's
  // hint, so the next step's query starts where it ended.
  bool within(const Vec3& x, int v, double limit) {
    surface_hint_at_[v] = x;
    return (x - projector_.closest_on_surface(x, surface_hint_[v])).norm() <= limit;
  }

  // A face's starting plane: its best-fit plane, about its centroid.
  void fit_plane(int f) {
    const FacePlaneFit fit = fit_face_plane(mesh_, f);
    normal_[f] = fit.normal;
    origin_[f] = fit.centroid;
    offset_[f] = 0;
  }

  void build_boundary() {
    is_boundary_ = boundary_vertices(mesh_);
    for (int v : opt_.feature_vertices)
      if (v >= 0 && v < mesh_.num_vertices()) is_boundary_[v] = 1;
    const bool any = std::find(is_boundary_.begin(), is_boundary_.end(), 1) != is_boundary_.end();
    use_boundary_ = opt_.use_boundary && any && projector_.has_boundary() && opt_.w_boundary > 0;
  }

  // Each moving vertex's closest points, except where its hint was found at its very position
  // (by the last step's distance check or boundary snap): a walk from there ends where it starts.
  void query_closest() {
    parallel_for(mesh_.num_vertices(), kItemsPerChunk, [&](int, int begin, int end) {
      for (int v = begin; v < end; ++v) {
        if (col_of_vertex_[v] < 0) continue;
        const Vec3& x = mesh_.V[v];
        if (x != surface_hint_at_[v]) projector_.closest_on_surface(x, surface_hint_[v]), surface_hint_at_[v] = x;
        if (use_boundary_ && is_boundary_[v] && x != boundary_hint_at_[v])
          projector_.closest_on_boundary(x, boundary_hint_[v]), boundary_hint_at_[v] = x;
      }
    });
  }

  // How many of [0, n) `test` holds for, each tested once in parallel chunks (`test` may change
  // only its own item's state).
  template <class Test>
  static int count_in_parallel(int n, const Test& test) {
    std::vector<int> part(size_t(parallel_chunks(n, kItemsPerChunk)), 0);
    parallel_for(n, kItemsPerChunk, [&](int chunk, int begin, int end) {
      for (int i = begin; i < end; ++i) part[size_t(chunk)] += test(i) ? 1 : 0;
    });
    int count = 0;
    for (int c : part) count += c;
    return count;
  }

  // Rows in the scaled unknowns u_v = δx_v / h, δn_f, e_f = δd_f / h; right-hand sides in edge
  // lengths, so every row is O(1) whatever the model's size. The regularisers penalise the step
  // only (their right-hand sides are zero), so they never bias where the iteration converges.
  void assemble() {
    rows_.clear();
    const double inv_h = 1.0 / h_;
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      const int cf = col_of_face_[f];
      if (cf < 0) continue;
      const Vec3& n = normal_[f];
      const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      for (int v : mesh_.F[f]) {
        const Vec3 rel = mesh_.V[v] - origin_[f];
        rows_.begin_row(-(n.dot(rel) - offset_[f]) * inv_h);
        const int cv = col_of_vertex_[v];
        if (cv >= 0)
          for (int k = 0; k < 3; ++k) rows_.add(cv + k, n[k]);
        rows_.add(cf, t1.dot(rel) * inv_h);
        rows_.add(cf + 1, t2.dot(rel) * inv_h);
        rows_.add(cf + 2, -1.0);
      }
    }
    for (int v = 0; v < mesh_.num_vertices(); ++v) {
      const int cv = col_of_vertex_[v];
      if (cv < 0) continue;
      const Vec3& x = mesh_.V[v];
      // Across the surface: motion along the normal of the closest input point; vertices that
      // were held on the distance limit are also pulled back towards the surface.
      const Vec3 nu = projector_.surface_normal(surface_hint_[v]);
      const double w = opt_.w_closeness * boost_[v];
      rows_.begin_row(boost_[v] > 1 ? -w * nu.dot(x - surface_hint_[v].point) * inv_h : 0.0);
      for (int k = 0; k < 3; ++k) rows_.add(cv + k, w * nu[k]);
      if (use_boundary_ && is_boundary_[v]) {
        const Vec3 t = projector_.boundary_direction(boundary_hint_[v]);
        const Vec3 p1 = t.unitOrthogonal(), p2 = t.cross(p1);
        const Vec3 off = x - boundary_hint_[v].point;
        for (const Vec3& p : {p1, p2}) {
          rows_.begin_row(-opt_.w_boundary * p.dot(off) * inv_h);
          for (int k = 0; k < 3; ++k) rows_.add(cv + k, opt_.w_boundary * p[k]);
        }
      }
      // Fairness: every motion, in any direction. (A coupling term, such as edge vectors kept,
      // fills the factor three times more for the same closeness and flatness.)
      for (int k = 0; k < 3; ++k) {
        rows_.begin_row(0.0);
        rows_.add(cv + k, opt_.w_fairness);
      }
    }
    rows_.finish();
  }

  void apply(const Eigen::VectorXd& delta) {
    for (int v = 0; v < mesh_.num_vertices(); ++v) {
      const int cv = col_of_vertex_[v];
      if (cv >= 0) mesh_.V[v] += h_ * Vec3(delta[cv], delta[cv + 1], delta[cv + 2]);
    }
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      const int cf = col_of_face_[f];
      if (cf < 0) continue;
      const Vec3 t1 = normal_[f].unitOrthogonal(), t2 = normal_[f].cross(t1);
      Vec3 n = normal_[f] + delta[cf] * t1 + delta[cf + 1] * t2;
      double d = offset_[f] + h_ * delta[cf + 2];
      const double len = n.norm();
      if (!(len > 1e-12)) {  // a collapsed normal: restart this face from its best-fit plane
        const FacePlaneFit fit = fit_face_plane(mesh_, f);
        normal_[f] = fit.normal;
        origin_[f] = fit.centroid;
        offset_[f] = 0;
        continue;
      }
      n /= len;
      d /= len;
      // Same plane, written about the face's new centroid.
      Vec3 c = Vec3::Zero();
      for (int v : mesh_.F[f]) c += mesh_.V[v];
      c /= double(mesh_.F[f].size());
      const double D = d + n.dot(origin_[f]);
      normal_[f] = n;
      origin_[f] = c;
      offset_[f] = D - n.dot(c);
    }
  }

  PolyMesh& mesh_;
  const SurfaceProjector& projector_;
  const GuidedProjectionOptions& opt_;
  double h_ = 1;
  std::vector<uint8_t> user_fixed_, has_plane_;
  int num_unknowns_ = 0;
  std::vector<int> col_of_vertex_, col_of_face_;
  std::vector<uint8_t> is_boundary_;
  bool use_boundary_ = false;
  std::vector<double> boost_;
  std::vector<ClosestHint> surface_hint_, boundary_hint_;
  std::vector<Vec3> surface_hint_at_, boundary_hint_at_;  // the positions the hints were found for
  std::vector<Vec3> normal_, origin_;
  std::vector<double> offset_;
  std::vector<double> ratio_, relative_, paper_;  // per face, as of the last worst_ratio
  std::vector<uint8_t> paper_stale_;             // per face: moved since its paper_ was computed
  LeastSquaresRows rows_;
  std::unique_ptr<NormalEquations> equations_;
  int factorizations_ = 0;
  double factor_flops_ = 0;
};

// The vertices of faces above `margin` and of two rings of faces around them; empty when that
// is most of the mesh (then every vertex moves). After the first steps the faces left are
// scattered, and a system over their neighbourhoods factorises in a fraction of the time of
// the whole one (on a 50k-triangle mesh, 60 % of its unknowns in a fifth of its flops).
//
// Two rings, not one: a vertex of a face around a hot face whose other faces hold fixed
// vertices sits on planes pinned by them, and when they are nearly parallel the hot face's
// plane meets them far away: such a vertex was pushed off the surface to the distance limit
// (a sliver cell on a folded plate's rim). With a second ring of free vertices those planes
// turn instead.
std::vector<uint8_t> vertices_near_hot_faces(const PolyMesh& mesh, const std::vector<double>& ratio, double margin) {
  // Above this share of the vertices the whole mesh moves: the neighbourhood's factor is then
  // nearly as large, and the fixed rest could only hold the step back.
  constexpr double kMaxLocalShare = 0.8;
  constexpr int kRings = 2;
  const int nv = mesh.num_vertices();
  std::vector<uint8_t> reached(nv, 0), moving(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (ratio[f] > margin)
      for (int v : mesh.F[f]) moving[v] = 1;
  for (int ring = 0; ring < kRings; ++ring) {
    reached = moving;
    for (const auto& face : mesh.F) {
      bool touches = false;
      for (int v : face) touches = touches || reached[v];
      if (touches)
        for (int v : face) moving[v] = 1;
    }
  }
  const long count = std::count(moving.begin(), moving.end(), uint8_t(1));
  if (double(count) > kMaxLocalShare * nv) moving.clear();
  return moving;
}

}  // namespace

std::vector<uint8_t> boundary_vertices(const PolyMesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  for (const auto& face : mesh.F)
    for (size_t i = 0; i < face.size(); ++i) {
      const int a = face[i], b = face[(i + 1) % face.size()];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<uint8_t> out(mesh.num_vertices(), 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) out[edges[i].first] = out[edges[i].second] = 1;
    i = j;
  }
  return out;
}

double max_relative_plane_distance(const PolyMesh& mesh) {
  double worst = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FacePlaneFit fit = fit_face_plane(mesh, f);  // triangles: distance 0
    if (fit.diameter > 0) worst = std::max(worst, fit.max_distance / fit.diameter);
  }
  return worst;
}

GuidedProjectionReport guided_projection(PolyMesh& mesh, const SurfaceProjector& projector,
                                         const GuidedProjectionOptions& opt, const CancelToken* cancel,
                                         FacePlanes* planes, const std::function<void(int, double)>& on_iteration,
                                         std::vector<ClosestHint>* surface_hints) {
  GuidedProjectionReport rep;
  GaussNewton gn(mesh, projector, opt);
  if (surface_hints && surface_hints->size() == size_t(mesh.num_vertices())) gn.surface_hints() = *surface_hints;
  // Stop well inside the tolerance: Rhino's IsPlanar(tol) fits its plane differently and was
  // measured to need up to 2.4 × this stage's plane distance, so a quarter leaves it room.
  constexpr double kMargin = 0.25;
  // Then at most a few more steps for faces above a fifth of the paper measure's 0.05 % (the
  // bound users quote from the paper), kept only when they improve that measure.
  constexpr double kPaperMargin = 0.01;
  constexpr int kPaperSteps = 3;
  std::vector<double> face_ratio, face_excess;
  double worst = gn.worst_ratio(opt.tolerance_absolute, opt.tolerance_relative, &face_ratio);
  double excess = gn.worst_excess(face_ratio, worst, kMargin, kPaperMargin, face_excess);
  rep.max_relative_before = gn.max_relative();
  rep.max_relative_history.push_back(rep.max_relative_before);
  auto count_above = [&] { return int(std::count_if(face_ratio.begin(), face_ratio.end(), [](double r) { return r > 1; })); };
  int above = count_above();
  std::vector<double> worst_history{worst};
  std::vector<int> above_history{above};
  // Gauss–Newton is not monotone far from a solution: the stage returns the iterate with the
  // fewest faces above the tolerance, among those the flattest (among those within the margin,
  // the one best in the paper measure). One face that a step sets back (where a crease meets
  // the boundary, say) must not cost the hundreds that it flattened.
  double best = worst, best_excess = excess;
  int best_above = above;
  bool at_best = true;
  std::vector<Vec3> best_positions = mesh.V;
  FacePlanes best_planes;
  if (planes) gn.planes(best_planes);
  constexpr int kMaxRejectedSteps = 6;
  int rejected_steps = 0, paper_steps = 0;
  bool moving_all = true;
  while (gn.has_unknowns() && (worst > kMargin || (excess > 1 && paper_steps < kPaperSteps)) &&
         rep.iterations < opt.max_iterations) {
    check_cancel(cancel, "planarize");
    const std::vector<Vec3> previous = mesh.V;
    if (worst <= kMargin) ++paper_steps;
    try {
      gn.step(rep);
    } catch (const SystemTooLarge& e) {
      rep.too_large = true;
      rep.factor_flops = e.flops;
      break;
    }
    ++rep.iterations;
    if (opt.snap_boundary) gn.snap_boundary();
    int held = 0;
    if (opt.hold_at_distance_limit) {
      held = gn.hold_within(opt.distance_limit);
      if (held > 0) rep.stopped_by_distance = true;
      rep.held_vertices = std::max(rep.held_vertices, held);
    } else if (gn.boost_beyond(opt.distance_limit * (1 + 1e-9)) > 0) {
      // The step left the limit: undo it and retry with those vertices weighing more; when that
      // keeps happening the faces are flat only farther away than allowed: stop there.
      mesh.V = previous;
      rep.stopped_by_distance = true;
      if (++rejected_steps > kMaxRejectedSteps) break;
      continue;
    }
    worst = gn.worst_ratio(opt.tolerance_absolute, opt.tolerance_relative, &face_ratio);
    excess = gn.worst_excess(face_ratio, worst, kMargin, kPaperMargin, face_excess);
    above = count_above();
    worst_history.push_back(worst);
    above_history.push_back(above);
    if (on_iteration) on_iteration(rep.iterations, worst);
    const bool better = best > kMargin ? above < best_above || (above == best_above && worst < best)
                                       : (worst <= kMargin && excess < best_excess);
    at_best = better;
    if (better) {
      best = worst;
      best_excess = excess;
      best_above = above;
      best_positions = mesh.V;
      if (planes) gn.planes(best_planes);
    }
    rep.max_relative_history.push_back(gn.max_relative());
    // Once most faces are flat, the next steps move only the neighbourhoods of the others.
    const std::vector<uint8_t> moving =
        vertices_near_hot_faces(mesh, worst > kMargin ? face_ratio : face_excess, worst > kMargin ? kMargin : 1.0);
    if (!moving.empty() || !moving_all) gn.select_unknowns(moving.empty() ? nullptr : &moving);
    moving_all = moving.empty();
    // When the last kWindow steps brought neither the worst face below the best one before
    // them nor fewer faces above the tolerance, they will not: stop (unless held vertices are
    // still gaining weight, which changes the next steps). Gauss–Newton is not monotone, so a
    // step that sets one face back does not stop it.
    constexpr int kWindow = 4;
    const size_t k = worst_history.size();
    auto window_min = [&](const auto& h) { return *std::min_element(h.end() - kWindow, h.end()); };
    auto before_min = [&](const auto& h) { return *std::min_element(h.begin(), h.end() - kWindow); };
    if (worst > kMargin && held == 0 && k > kWindow && window_min(worst_history) > 0.99 * before_min(worst_history) &&
        window_min(above_history) >= before_min(above_history))
      break;
  }
  if (!at_best) mesh.V = best_positions;
  gn.worst_ratio(opt.tolerance_absolute, opt.tolerance_relative, &face_ratio, true);
  rep.faces_above_tolerance = int(std::count_if(face_ratio.begin(), face_ratio.end(), [](double r) { return r > 1; }));
  rep.converged = rep.faces_above_tolerance == 0;
  rep.max_relative_after = gn.max_relative();
  rep.factorizations = gn.factorizations();
  if (!rep.too_large) rep.factor_flops = gn.factor_flops();
  if (planes) *planes = std::move(best_planes);
  if (surface_hints) *surface_hints = gn.surface_hints();
  return rep;
}

}  // namespace dupin::planarize_detail
