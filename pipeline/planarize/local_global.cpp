// Local/global planarization with a constant system matrix (paper §6 "Planarization post
// processing"; Bouaziz 2012 ShapeUp; Liu 2006 quad planarity for the QuadRuns variant): the soft
// solver of stage 8, used alone (solver = local_global) or as the warm start of guided projection.
#include "planarize/local_global.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "measure/measure.h"
#include "planarize/closest.h"
#include "core/sparse_cholesky.h"

namespace dupin {
namespace {
using planarize_detail::ClosestHint;

using planarize_detail::SurfaceProjector;
using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;
using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;

struct PlanarityStats {
  double max = 0, mean = 0;
};

// The paper's per-face planarity (measure stage, so the reported and the optimised figures are
// the same function) aggregated over faces, in parallel chunks whose max and sum are combined in
// chunk order.
PlanarityStats measure(const PolyMesh& m, std::vector<double>* per_face) {
  constexpr int kFacesPerChunk = 1024;
  if (per_face) per_face->assign(m.F.size(), 0.0);
  std::vector<PlanarityStats> part(size_t(parallel_chunks(m.num_faces(), kFacesPerChunk)));
  parallel_for(m.num_faces(), kFacesPerChunk, [&](int chunk, int begin, int end) {
    PlanarityStats& q = part[size_t(chunk)];
    for (int f = begin; f < end; ++f) {
      if (m.F[f].size() < 4) continue;
      const double p = paper_planarity_percent(m, f);
      if (per_face) (*per_face)[f] = p;
      q.max = std::max(q.max, p);
      q.mean += p;
    }
  });
  PlanarityStats s;
  for (const PlanarityStats& q : part) s.max = std::max(s.max, q.max), s.mean += q.mean;
  if (!m.F.empty()) s.mean /= double(m.F.size());
  return s;
}

// A group of vertices that the local step projects onto one best-fit plane: a face (Plane) or a
// run of 4 consecutive face vertices (QuadRuns).
struct Group {
  int begin = 0, size = 0;  //!< range in Solver::group_vertices_
  double weight = 0;
};

struct EnergyTerms {
  double planarity = 0, closeness = 0, fairness = 0, boundary = 0;
  double max_distance = 0;  //!< max vertex distance to the surface (normalised units)
};

class Solver {
 public:
  Solver(const PolyMesh& mesh, const SurfaceProjector& projector, const PlanarizeOptions& opt)
      : opt_(opt), mesh_(mesh), projector_(projector) {
    n_ = mesh.num_vertices();
    build_groups();
    build_boundary();
    build_laplacian();
    build_free_index();
    X_.resize(n_, 3);
    for (int v = 0; v < n_; ++v) X_.row(v) = mesh.V[v].transpose();
    X0_ = X_;
    fair_rhs_ = LtL_ * X0_;
    surface_hint_.assign(n_, {});
    boundary_hint_.assign(n_, {});
    C_.setZero(n_, 3);
    B_.setZero(n_, 3);
    P_.setZero(n_, 3);
  }

  //! Closeness weight of the current phase.
  double wc() const { return opt_.w_closeness * closeness_scale_; }
  bool has_boundary_vertices() const { return num_boundary_ > 0; }
  bool reference_has_boundary() const { return projector_.has_boundary(); }

  //! Factorises the free-vertex block of A for the given planarity/boundary multiplier.
  void factorize(double scale, double closeness_scale) {
    scale_ = scale;
    closeness_scale_ = closeness_scale;
    if (group_matrix_.rows() != n_) build_group_matrix();
    std::vector<Triplet> t;
    t.reserve(size_t(n_));
    for (int v = 0; v < n_; ++v) {
      double d = wc();
      if (use_boundary_ && is_boundary_[v]) d += opt_.w_boundary * scale;
      t.emplace_back(v, v, d);
    }
    SpMat A(n_, n_);
    A.setFromTriplets(t.begin(), t.end());
    A += (opt_.w_planarity * scale) * group_matrix_;
    if (opt_.w_fairness > 0) A += opt_.w_fairness * LtL_;

    // Eliminate the fixed vertices: A_ff x_f = rhs_f − A_fc x_c, the last part constant.
    fixed_offset_.setZero(num_free_, 3);
    SpMat Aff;
    if (num_free_ == n_) {
      Aff = std::move(A);
    } else {
      std::vector<Triplet> tf;
      tf.reserve(A.nonZeros());
      for (int c = 0; c < A.outerSize(); ++c)
        for (SpMat::InnerIterator it(A, c); it; ++it) {
          int r = int(it.row());
          if (free_index_[r] < 0) continue;
          if (free_index_[c] >= 0)
            tf.emplace_back(free_index_[r], free_index_[c], it.value());
          else
            fixed_offset_.row(free_index_[r]) -= it.value() * X0_.row(c);
        }
      Aff.resize(num_free_, num_free_);
      Aff.setFromTriplets(tf.begin(), tf.end());
    }
    // The sparsity pattern is the same in every phase: order and analyse it once.
    // AMD: one or two factorisations do not repay a nested dissection's analysis.
    // Supernodal where CHOLMOD finds it pays (each face couples all its vertices, so the factor
    // has dense blocks): 0.36 → 0.21 s on a 50k-triangle mesh.
    CholeskyOptions order;
    order.supernodal = true;
    if (!analysed_) analysed_ = cholesky_.analyze(Aff, order);
    if (!analysed_ || !cholesky_.factorize(Aff))
      throw SolverError("planarize: factorisation of the " + std::to_string(num_free_) +
                        "-vertex system failed (is w_closeness zero with nothing fixed?)");
    ++factorizations_;
  }

  //! Local step at the current X: best-fit planes, closest points; returns the soft energy.
  //! Planes and closest points in parallel chunks (each group's plane and each vertex's point on
  //! its own), the planes' projections gathered and the sums added in order: the same bits with
  //! any number of threads.
  EnergyTerms local_step() {
    EnergyTerms e;
    constexpr int kGroupsPerChunk = 512, kVerticesPerChunk = 512;
    const int ng = int(groups_.size());
    group_centroid_.resize(size_t(ng));
    group_normal_.resize(size_t(ng));
    parallel_for(ng, kGroupsPerChunk, [&](int, int begin, int end) {
      for (int k = begin; k < end; ++k) {
        const Group& g = groups_[size_t(k)];
        Vec3 c = Vec3::Zero();
        for (int i = 0; i < g.size; ++i) c += X_.row(group_vertices_[g.begin + i]).transpose();
        c /= g.size;
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int i = 0; i < g.size; ++i) {
          Vec3 d = X_.row(group_vertices_[g.begin + i]).transpose() - c;
          cov.noalias() += d * d.transpose();
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
        es.computeDirect(cov);
        group_centroid_[size_t(k)] = c;
        group_normal_[size_t(k)] = es.eigenvectors().col(0);  // smallest eigenvalue first
      }
    });
    P_.setZero();
    for (int k = 0; k < ng; ++k) {
      const Group& g = groups_[size_t(k)];
      const Vec3& c = group_centroid_[size_t(k)];
      const Vec3& nrm = group_normal_[size_t(k)];
      for (int i = 0; i < g.size; ++i) {
        int v = group_vertices_[g.begin + i];
        Vec3 d = X_.row(v).transpose() - c;
        double h = d.dot(nrm);
        P_.row(v) += g.weight * (d - h * nrm).transpose();
        e.planarity += g.weight * h * h;
      }
    }
    struct Partial {
      double closeness = 0, max_distance = 0, boundary = 0;
    };
    std::vector<Partial> part(size_t(parallel_chunks(n_, kVerticesPerChunk)));
    parallel_for(n_, kVerticesPerChunk, [&](int chunk, int begin, int end) {
      Partial& q = part[size_t(chunk)];
      for (int v = begin; v < end; ++v) {
        Vec3 x = X_.row(v).transpose();
        Vec3 cp = projector_.closest_on_surface(x, surface_hint_[v]);
        C_.row(v) = cp.transpose();
        const double d2 = (x - cp).squaredNorm();
        q.closeness += d2;
        q.max_distance = std::max(q.max_distance, d2);
        if (use_boundary_ && is_boundary_[v]) {
          Vec3 bp = projector_.closest_on_boundary(x, boundary_hint_[v]);
          B_.row(v) = bp.transpose();
          q.boundary += (x - bp).squaredNorm();
        }
      }
    });
    for (const Partial& q : part) {
      e.closeness += q.closeness;
      e.max_distance = std::max(e.max_distance, q.max_distance);
      e.boundary += q.boundary;
    }
    if (opt_.w_fairness > 0) e.fairness = ((L_ * X_) - (L_ * X0_)).squaredNorm();
    e.max_distance = std::sqrt(e.max_distance);
    return e;
  }

  double soft_energy(const EnergyTerms& e) const {
    return opt_.w_planarity * e.planarity + opt_.w_closeness * e.closeness +
           opt_.w_fairness * e.fairness + opt_.w_boundary * e.boundary;
  }
  //! The energy the current phase minimises (monotone under plain local/global steps).
  double phase_energy(const EnergyTerms& e) const {
    return scale_ * opt_.w_planarity * e.planarity + wc() * e.closeness +
           opt_.w_fairness * e.fairness + scale_ * opt_.w_boundary * e.boundary;
  }

  //! Global step: one back-substitution with the #free by 3 right-hand side; returns the new
  //! free positions without applying them.
  MatX3 global_solve() const {
    MatX3 rhs = fixed_offset_;
    const double wp = opt_.w_planarity * scale_, wb = opt_.w_boundary * scale_;
    for (int v = 0; v < n_; ++v) {
      int i = free_index_[v];
      if (i < 0) continue;
      rhs.row(i) += wp * P_.row(v) + wc() * C_.row(v);
      if (opt_.w_fairness > 0) rhs.row(i) += opt_.w_fairness * fair_rhs_.row(v);
      if (use_boundary_ && is_boundary_[v]) rhs.row(i) += wb * B_.row(v);
    }
    MatX3 sol = cholesky_.solve(rhs);  // the three coordinates in one call
    if (sol.rows() != num_free_ || !sol.allFinite())
      throw SolverError("planarize: the global step produced non-finite positions");
    return sol;
  }

  MatX3 free_positions() const {
    MatX3 x(num_free_, 3);
    for (int v = 0; v < n_; ++v)
      if (free_index_[v] >= 0) x.row(free_index_[v]) = X_.row(v);
    return x;
  }
  void set_free_positions(const MatX3& x) {
    for (int v = 0; v < n_; ++v)
      if (free_index_[v] >= 0) X_.row(v) = x.row(free_index_[v]);
  }
  int num_free() const { return num_free_; }

  //! Puts every boundary vertex on its closest point of the input boundary polyline.
  void snap_boundary() {
    if (!use_boundary_) return;
    for (int v = 0; v < n_; ++v)
      if (is_boundary_[v] && free_index_[v] >= 0)
        X_.row(v) = projector_.closest_on_boundary(X_.row(v).transpose(), boundary_hint_[v]).transpose();
  }

  //! Pulls every free vertex farther than `limit` from the input surface back onto that offset
  //! (along the line to its closest point); returns how many moved.
  int hold_within(double limit) {
    int held = 0;
    for (int v = 0; v < n_; ++v) {
      if (free_index_[v] < 0) continue;
      const Vec3 x = X_.row(v).transpose();
      ClosestHint walk = surface_hint_[v];  // a walk's point bounds the distance from above
      if ((x - projector_.closest_on_surface(x, walk)).norm() <= limit) continue;
      const Vec3 cp = projector_.closest_on_surface(x, surface_hint_[v], true);
      const double d = (x - cp).norm();
      if (d <= limit) continue;
      X_.row(v) = (cp + (x - cp) * (limit / d)).transpose();
      ++held;
    }
    return held;
  }

  double max_surface_distance() { return projector_.max_distance_to_surface(positions(), surface_hint_); }

  std::vector<Vec3> positions() const {
    std::vector<Vec3> V(n_);
    for (int v = 0; v < n_; ++v) V[v] = X_.row(v).transpose();
    return V;
  }

  int factorizations() const { return factorizations_; }
  std::vector<ClosestHint>& surface_hints() { return surface_hint_; }
  void set_use_boundary(bool b) { use_boundary_ = b && num_boundary_ > 0; }

 private:
  void build_groups() {
    for (int f = 0; f < mesh_.num_faces(); ++f) {
      const auto& face = mesh_.F[f];
      const int k = int(face.size());
      if (k < 4) continue;  // triangles are planar
      if (opt_.method == PlanarizeMethod::Plane) {
        groups_.push_back({int(group_vertices_.size()), k, 1.0});
        group_vertices_.insert(group_vertices_.end(), face.begin(), face.end());
      } else {
        // Every vertex of a k-gon (k ≥ 4) lies in exactly 4 runs: weight ¼ keeps the term on
        // the same scale as the per-face plane.
        for (int i = 0; i < k; ++i) {
          groups_.push_back({int(group_vertices_.size()), 4, 0.25});
          for (int j = 0; j < 4; ++j) group_vertices_.push_back(face[(i + j) % k]);
        }
      }
    }
  }

  void build_boundary() {
    std::map<std::pair<int, int>, int> count;
    for (const auto& face : mesh_.F)
      for (size_t i = 0; i < face.size(); ++i) {
        int a = face[i], b = face[(i + 1) % face.size()];
        ++count[{std::min(a, b), std::max(a, b)}];
        neighbours_.push_back({a, b});
      }
    is_boundary_.assign(n_, 0);
    for (const auto& [e, c] : count)
      if (c == 1) is_boundary_[e.first] = is_boundary_[e.second] = 1;
    for (int v : opt_.feature_vertices)
      if (v >= 0 && v < n_) is_boundary_[v] = 1;  // kept on the feature polylines
    num_boundary_ = int(std::count(is_boundary_.begin(), is_boundary_.end(), 1));
    use_boundary_ = num_boundary_ > 0 && projector_.has_boundary() && opt_.w_boundary > 0;
    // neighbours_ holds each directed face edge; keep each undirected edge once.
    for (auto& e : neighbours_)
      if (e.first > e.second) std::swap(e.first, e.second);
    std::sort(neighbours_.begin(), neighbours_.end());
    neighbours_.erase(std::unique(neighbours_.begin(), neighbours_.end()), neighbours_.end());
  }

  // Σ_groups weight · (I − 11ᵀ/size) on the group's vertices: the planarity term's matrix at
  // unit weight (phases only rescale it).
  void build_group_matrix() {
    std::vector<Triplet> t;
    t.reserve(size_t(group_vertices_.size()) * 6);
    for (const auto& g : groups_) {
      const double inv = 1.0 / g.size;
      for (int i = 0; i < g.size; ++i)
        for (int j = 0; j < g.size; ++j) {
          int a = group_vertices_[g.begin + i], b = group_vertices_[g.begin + j];
          t.emplace_back(a, b, g.weight * ((i == j ? 1.0 : 0.0) - inv));
        }
    }
    group_matrix_.resize(n_, n_);
    group_matrix_.setFromTriplets(t.begin(), t.end());
  }

  void build_laplacian() {
    std::vector<int> degree(n_, 0);
    for (const auto& [a, b] : neighbours_) ++degree[a], ++degree[b];
    std::vector<Triplet> t;
    t.reserve(n_ + 2 * neighbours_.size());
    for (int v = 0; v < n_; ++v)
      if (degree[v] > 0) t.emplace_back(v, v, 1.0);
    for (const auto& [a, b] : neighbours_) {
      t.emplace_back(a, b, -1.0 / degree[a]);
      t.emplace_back(b, a, -1.0 / degree[b]);
    }
    L_.resize(n_, n_);
    L_.setFromTriplets(t.begin(), t.end());
    LtL_ = SpMat(L_.transpose()) * L_;
  }

  void build_free_index() {
    free_index_.assign(n_, 0);
    for (size_t i = 0; i < opt_.fixed_vertices.size(); ++i) {
      int v = opt_.fixed_vertices[i];
      if (v < 0 || v >= n_)
        throw InvalidInput("planarize: fixed vertex " + std::to_string(v) + " is out of range [0, " +
                               std::to_string(n_) + ")",
                           "planarize.fixed_vertices[" + std::to_string(i) + "]");
      free_index_[v] = -1;
    }
    num_free_ = 0;
    for (int v = 0; v < n_; ++v)
      if (free_index_[v] == 0) free_index_[v] = num_free_++;
  }

  const PlanarizeOptions& opt_;
  const PolyMesh& mesh_;
  const SurfaceProjector& projector_;
  int n_ = 0, num_free_ = 0, num_boundary_ = 0;
  bool use_boundary_ = false;
  bool analysed_ = false;
  double scale_ = 1, closeness_scale_ = 1;
  int factorizations_ = 0;
  std::vector<Group> groups_;
  std::vector<Vec3> group_centroid_, group_normal_;  // local-step scratch: each group's plane
  std::vector<int> group_vertices_;
  std::vector<std::pair<int, int>> neighbours_;
  std::vector<uint8_t> is_boundary_;
  std::vector<int> free_index_;
  SpMat L_, LtL_, group_matrix_;
  MatX3 X_, X0_, fair_rhs_, fixed_offset_;
  MatX3 P_, C_, B_;  // local-step targets: planarity (weighted, centred), surface, boundary
  std::vector<ClosestHint> surface_hint_, boundary_hint_;
  SparseCholesky cholesky_;
};

// Anderson acceleration of the fixed-point map x ↦ G(x) = global(local(x)) (Peng et al. 2018,
// "Anderson acceleration for geometry optimization"): extrapolate from the last `depth` residuals
// f = G(x) − x. The caller keeps it safe by rejecting steps that raise the energy.
class Anderson {
 public:
  explicit Anderson(int depth) : depth_(depth) {}
  void reset() {
    dF_.clear();
    dG_.clear();
    has_prev_ = false;
  }
  MatX3 step(const MatX3& x, const MatX3& g) {
    MatX3 f = g - x;
    if (depth_ <= 0) return g;
    if (has_prev_) {
      dF_.push_back(f - f_prev_);
      dG_.push_back(g - g_prev_);
      if (int(dF_.size()) > depth_) {
        dF_.erase(dF_.begin());
        dG_.erase(dG_.begin());
      }
    }
    f_prev_ = f;
    g_prev_ = g;
    has_prev_ = true;
    if (dF_.empty()) return g;
    const int m = int(dF_.size());
    // Small normal equations on the m difference columns, scaled to unit diagonal and lightly
    // regularised so near-collinear history does not blow up γ.
    Eigen::MatrixXd H(m, m);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      b(i) = (dF_[i].array() * f.array()).sum();
      for (int j = 0; j <= i; ++j) H(i, j) = H(j, i) = (dF_[i].array() * dF_[j].array()).sum();
    }
    Eigen::VectorXd d = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    Eigen::MatrixXd Hs = d.asDiagonal() * H * d.asDiagonal();
    Hs.diagonal().array() += 1e-10;
    Eigen::VectorXd gamma = d.asDiagonal() * Hs.ldlt().solve(d.asDiagonal() * b);
    if (!gamma.allFinite()) return g;
    MatX3 out = g;
    for (int i = 0; i < m; ++i) out -= gamma(i) * dG_[i];
    return out;
  }

 private:
  int depth_;
  std::vector<MatX3> dF_, dG_;
  MatX3 f_prev_, g_prev_;
  bool has_prev_ = false;
};

bool reached(const PlanarityStats& s, const PlanarizeOptions& opt) {
  return s.max < opt.target_planarity && s.mean < opt.target_mean_planarity;
}

}  // namespace

namespace planarize_detail {

PlanarizeResult planarize_local_global(const PolyMesh& mesh, const SurfaceProjector& projector,
                                       const PlanarizeOptions& opt, int max_iterations,
                                       const CancelToken* cancel,
                                       const std::function<void(double)>& done_fraction,
                                       std::vector<ClosestHint>* surface_hints, bool final_measures) {
  PlanarizeResult res;
  auto& rep = res.report;
  res.mesh = mesh;

  Solver solver(mesh, projector, opt);
  if (surface_hints && surface_hints->size() == size_t(mesh.num_vertices())) solver.surface_hints() = *surface_hints;
  if (solver.has_boundary_vertices() && !solver.reference_has_boundary())
    rep.warnings.push_back("planarize: the mesh has boundary vertices but the reference surface is "
                           "closed; boundary vertices are only kept close to the surface");
  check_cancel(cancel, "planarize");

  const PlanarityStats before = measure(mesh, &res.planarity_before);
  rep.max_planarity_before = before.max;
  rep.mean_planarity_before = before.mean;

  // Factorised before the first step only: a warm start of zero steps costs no factorisation.
  bool factorized = false;
  bool strict = false;
  // Max and mean planarity after each global step of the current phase (index 0: phase start).
  std::vector<PlanarityStats> history;
  auto progress_over = [&](int window) {
    // Relative decrease of max and mean over the last `window` steps; the better one counts,
    // since the max can sit on one stubborn face while the rest still improves.
    const auto& a = history[history.size() - 1 - window];
    const auto& b = history.back();
    double pm = a.max > 0 ? (a.max - b.max) / a.max : 0;
    double pa = a.mean > 0 ? (a.mean - b.mean) / a.mean : 0;
    return std::max(pm, pa);
  };

  PlanarityStats cur = before;
  Anderson anderson(opt.anderson_depth);
  // Boundary vertices are projected onto the input boundary after every step (a hard
  // constraint by projection); the w_b term in the matrix only damps their motion across it.
  if (opt.snap_boundary) solver.snap_boundary();
  EnergyTerms e = solver.local_step();
  rep.energy_before = solver.soft_energy(e);
  double energy = solver.phase_energy(e);
  // A noisy input may start farther than the limit; never let it get worse than it came.
  const double distance_limit = std::max(
      {opt.max_surface_distance, opt.max_surface_distance_edge_fraction * mean_edge_length(mesh), e.max_distance});
  std::vector<double> energies{energy};  // phase energy after each step of the current phase
  for (;;) {
    res.mesh.V = solver.positions();
    cur = measure(res.mesh, nullptr);
    history.push_back(cur);
    rep.max_history.push_back(cur.max);
    rep.mean_history.push_back(cur.mean);
    if (reached(cur, opt) || rep.iterations >= max_iterations || solver.num_free() == 0) break;
    check_cancel(cancel, "planarize");
    if (done_fraction) done_fraction(double(rep.iterations) / max_iterations);

    const int w = opt.soft_window;
    const bool full_window = int(history.size()) > w;
    if (opt.strict_phase && !strict && full_window && progress_over(w) < opt.soft_progress) {
      // The soft weights have found their compromise above the target: let planarity win.
      strict = true;
      solver.factorize(opt.strict_factor, opt.strict_closeness_factor);
      factorized = true;
      history.assign(1, cur);
      anderson.reset();
      energy = solver.phase_energy(e);
      energies.assign(1, energy);
    } else if ((strict || !opt.strict_phase) && int(energies.size()) > w &&
               energies[energies.size() - 1 - w] - energies.back() <
                   opt.stagnation * w * energies[energies.size() - 1 - w]) {
      // Stagnation is judged on the energy the phase minimises: planarity alone can plateau for
      // a few accelerated steps and then drop again.
      break;
    }

    if (!factorized) solver.factorize(1.0, 1.0), factorized = true;
    const MatX3 x = solver.free_positions();
    const MatX3 g = solver.global_solve();
    ++rep.iterations;
    if (strict) ++rep.strict_iterations;
    solver.set_free_positions(anderson.step(x, g));
    if (opt.snap_boundary) solver.snap_boundary();
    e = solver.local_step();
    double next = solver.phase_energy(e);
    if (opt.anderson_depth > 0 && next > energy) {
      // The extrapolation overshot: fall back to the plain step, which never raises the energy.
      solver.set_free_positions(g);
      if (opt.snap_boundary) solver.snap_boundary();
      e = solver.local_step();
      next = solver.phase_energy(e);
      anderson.reset();
      ++rep.anderson_rejections;
    }
    if (opt.hold_at_distance_limit && e.max_distance > distance_limit) {
      // Vertices that would leave the limit are held on it; the others go on flattening.
      rep.held_vertices = std::max(rep.held_vertices, solver.hold_within(distance_limit));
      if (opt.snap_boundary) solver.snap_boundary();
      e = solver.local_step();
      next = solver.phase_energy(e);
      rep.stopped_by_distance = true;
    }
    if (e.max_distance > distance_limit * (1 + 1e-9)) {
      // Planar faces only far from the surface: the input's faces do not fit the local
      // curvature (convex hexagons on a saddle, say). Keep the last iterate within the limit.
      solver.set_free_positions(x);
      e = solver.local_step();
      --rep.iterations;
      if (strict) --rep.strict_iterations;
      rep.stopped_by_distance = true;
      std::ostringstream msg;
      msg << "planarize: stopped at max planarity " << cur.max << " % because going on would move vertices "
          << "farther than " << distance_limit << " from the input surface";
      rep.warnings.push_back(msg.str());
      break;
    }
    energy = next;
    energies.push_back(energy);
  }

  res.mesh.V = solver.positions();
  rep.energy = solver.soft_energy(e);  // every exit above leaves e at the current positions
  rep.max_planarity_after = cur.max;   // measured at the loop's last check, at these positions
  rep.mean_planarity_after = cur.mean;
  rep.reached_target = cur.max < opt.target_planarity;
  if (final_measures) {
    measure(res.mesh, &res.planarity_after);
    rep.max_surface_distance = solver.max_surface_distance();
  }
  rep.factorizations = solver.factorizations();
  if (surface_hints) *surface_hints = solver.surface_hints();
  return res;
}

}  // namespace planarize_detail
}  // namespace dupin
