// Stage 5: seamless hexagonal parametrization in lattice coordinates as a mixed-integer Poisson
// problem (Nieser et al. 2012; Bommes et al. 2009 MIQ), on the abstract curvature shape
// (docs/method.md "Hexagonal lattice", "Seamless parametrization").
//
// Unknowns: one base value per vertex (continuous) and, as integers, the translation of each cut
// chain and the position of each singular vertex; every wedge is an integer-affine function of
// those (cut_graph.h), so the transitions are exact by construction. The integer closure
// constraints are eliminated exactly (rounding.h); the continuous part is eliminated by one
// sparse factorisation (Schur complement onto the few integer unknowns), then greedy rounding.
#include "param/param.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "core/errors.h"
#include "core/sparse_cholesky.h"
#include "param/cut_graph.h"
#include "param/rounding.h"

namespace dupin {

Mat2i lattice_rotation(int k) {
  k = ((k % 6) + 6) % 6;
  Mat2i R;
  R << 0, -1, 1, 1;
  Mat2i M = Mat2i::Identity();
  for (int i = 0; i < k; ++i) M = R * M;
  return M;
}

namespace {

using namespace param_detail;
using SpMat = Eigen::SparseMatrix<double>;
constexpr double kPi = 3.14159265358979323846;
const double kSqrt3 = std::sqrt(3.0);
// Near-degenerate images have unbounded σ₁/σ₂; the mean caps them so a few faces at a
// singularity do not hide the typical distortion (the max reports them).
constexpr double kDistortionCap = 10.0;

struct Coef {
  int col;
  Vec2 v;
};

// Per-face data of the Poisson energy.
struct FaceGeom {
  std::array<Vec2, 3> grad;  // ∇φ_c in the q-frame
  Eigen::Matrix2d J;         // target Jacobian (q → (a, b))
  double area;
};

// Singular values of a 2×2 matrix and the sign of its determinant.
void sv2(const Eigen::Matrix2d& M, double* s1, double* s2) {
  const double a = M(0, 0), b = M(0, 1), c = M(1, 0), d = M(1, 1);
  const double e = 0.5 * (a + d), f = 0.5 * (a - d), g = 0.5 * (c + b), hh = 0.5 * (c - b);
  const double q = std::hypot(e, hh), r = std::hypot(f, g);
  *s1 = q + r;
  *s2 = q - r;  // negative when det < 0
}

// A wedge held on a lattice line: c·(a, b) = target for one of the three line families
// c ∈ {(0, 1), (1, 0), (1, 1)} (rows along the a-axis, the 60° and the 120° directions).
struct LineTerm {
  int wedge;
  Vec2 c;
  double target, weight;
};

class Problem {
 public:
  Problem(const TriMesh& m, const TriTopology& t, const CurvatureShape& shape, const CutLayout& L,
          const IntegerSpace& Z, const std::vector<int>& sing_index, const std::vector<int>& xcol,
          int nx, double h, const std::vector<double>& size)
      : m_(m), t_(t), L_(L), nx_(nx), ny_(Z.num_free()), size_(size) {
    const int nf = m.num_faces();
    geom_.resize(nf);
    Eigen::Matrix2d Binv;
    Binv << 1.0, -1.0 / kSqrt3, 0.0, 2.0 / kSqrt3;
    Binv /= h;
    for (int f = 0; f < nf; ++f) {
      FaceGeom& g = geom_[f];
      const auto& q = shape.q[f];
      g.area = shape.area[f];
      for (int c = 0; c < 3; ++c) {
        const Vec2 e = q[(c + 2) % 3] - q[(c + 1) % 3];
        g.grad[c] = Vec2(-e.y(), e.x()) / (2 * g.area);
      }
      const double phi = L.combed_angle[f];
      Eigen::Matrix2d Rm;
      Rm << std::cos(phi), std::sin(phi), -std::sin(phi), std::cos(phi);
      g.J = Binv * Rm;
      if (!size_.empty()) g.J /= size_[f];  // the lattice spacing follows the size field
    }
    // Wedge forms as linear combinations of the columns [x | y].
    const int nC = static_cast<int>(L.chains.size());
    wcoef_.resize(L.wedges.size());
    for (size_t w = 0; w < L.wedges.size(); ++w) {
      const WedgeForm& wf = L.wedges[w];
      std::map<int, Vec2> acc;
      const Mat2i RK = lattice_rotation(wf.K);
      auto add_int = [&](int unknown, const Vec2& vec) {
        for (const auto& [y, c] : Z.expression(unknown)) {
          auto [it, ins] = acc.emplace(nx_ + y, Vec2::Zero());
          it->second += double(c) * vec;
        }
      };
      const int v = wf.vertex;
      for (int j = 0; j < 2; ++j) {
        const Vec2 col = RK.col(j).cast<double>();
        if (sing_index[v] >= 0) add_int(2 * nC + 2 * sing_index[v] + j, col);
        else if (xcol[v] >= 0) {
          auto [it, ins] = acc.emplace(xcol[v] + j, Vec2::Zero());
          it->second += col;
        }
      }
      for (const auto& [ch, M] : wf.terms)
        for (int j = 0; j < 2; ++j) add_int(2 * ch + j, M.col(j).cast<double>());
      for (const auto& [col, vec] : acc)
        if (vec != Vec2::Zero()) wcoef_[w].push_back({col, vec});
    }
    weight_.assign(nf, 1.0);
  }

  // New per-face size targets: the targets' Jacobians are rescaled (call assemble(false) after).
  void rescale_targets(const std::vector<double>& size) {
    for (size_t f = 0; f < size.size(); ++f) geom_[f].J *= size_[f] / size[f];
    size_ = size;
  }
  const std::vector<double>& size() const { return size_; }
  const CutLayout& layout() const { return L_; }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::vector<double>& weights() { return weight_; }
  // New terms can couple a and b of a vertex: the pattern is analysed again (in the same order).
  void set_line_terms(std::vector<LineTerm> terms) { lines_ = std::move(terms), analyzed_ = false; }

  // Assembles A_xx (sparse), A_xy (sparse, nx × ny), A_yy (dense), b_x, b_y.
  // With matrix = false only b_x, b_y (the targets moved, the weights did not).
  void assemble(bool matrix = true) {
    std::vector<Eigen::Triplet<double>> txx, txy;
    if (matrix) txx.reserve(m_.num_faces() * 40);
    if (matrix) Ayy_ = Eigen::MatrixXd::Zero(ny_, ny_);
    bx_ = Eigen::VectorXd::Zero(nx_);
    by_ = Eigen::VectorXd::Zero(ny_);
    auto rhs = [&](int ci, double bi) {
      if (ci < nx_) bx_[ci] += bi;
      else by_[ci - nx_] += bi;
    };
    auto entry = [&](int ci, int cj, double a) {
      if (ci < nx_ && cj < nx_) {
        if (cj <= ci) txx.emplace_back(ci, cj, a);
      } else if (ci < nx_) {
        txy.emplace_back(ci, cj - nx_, a);
      } else if (cj >= nx_) {
        Ayy_(ci - nx_, cj - nx_) += a;
      }
    };
    FaceScratch scratch;
    for (int f = 0; f < m_.num_faces(); ++f) face_terms(f, matrix, scratch, entry, rhs);
    line_terms(matrix, entry, rhs, [](int) { return true; });
    if (!matrix) return;
    if (!scatter(txx, Axx_, xx_slot_)) set_pattern(txx, nx_, Axx_, xx_slot_);
    if (!scatter(txy, Axy_, xy_slot_)) set_pattern(txy, ny_, Axy_, xy_slot_);
  }

  void factorize() {
    if (nx_ == 0) return;
    if (!analyzed_) {
      CholeskyOptions order;
      // The whole map is factorised once (stiffening re-solves only around the flips), and
      // AMD's cheaper analysis repays its extra flops up to large meshes: analysis and
      // factorisation took 0.13 s against nested dissection's 0.19 s on a 50k-triangle mesh,
      // 0.80 against 1.08 s on a 200k one, 5.0 against 5.4 s on an 800k one (where its factor
      // needs 2.4× the flops, and more memory). Nested dissection from 500k unknowns, then. It
      // orders vertices (a vertex's two unknowns are consecutive and couple alike), which halves
      // the graph METIS bisects. Supernodal where CHOLMOD finds it pays.
      order.nested_dissection = nx_ >= 500000;
      order.block = 2;
      order.supernodal = true;
      // Line terms couple a wedge's own unknowns only (a vertex's two, and integers), so the
      // vertices' graph and its order stay; the pattern is analysed again (0.1 s less each).
      order.reuse_order = solver_.analyzed();
      analyzed_ = solver_.analyze(Axx_, order);
    }
    if (!analyzed_ || !solver_.factorize(Axx_))
      throw SolverError("param: factorisation of the Poisson system failed (" +
                        std::to_string(nx_) + " unknowns)");
  }

  Eigen::VectorXd solve_x(const Eigen::VectorXd& y) const {
    if (nx_ == 0) return Eigen::VectorXd();
    Eigen::VectorXd rhs = bx_;
    if (ny_ > 0) rhs -= Axy_ * y;
    Eigen::VectorXd x = solver_.solve(rhs);
    if (x.size() != nx_) throw SolverError("param: the Poisson solve failed (" + std::to_string(nx_) + " unknowns)");
    return x;
  }

  // x re-solved over the columns marked in `moving` (#x), the others held at `x_now`:
  // A_mm x_m = b_m − A_my y − A_mf x_f, assembled from the faces and line terms that hold a
  // moving column only and factorised on its own (the whole system and its factor stay).
  // Empty when that system cannot be factorised.
  Eigen::VectorXd solve_x_around(const Eigen::VectorXd& y, const Eigen::VectorXd& x_now,
                                 const std::vector<uint8_t>& moving) const {
    std::vector<int> local(nx_, -1);
    int nm = 0;
    for (int c = 0; c < nx_; ++c)
      if (moving[c]) local[c] = nm++;
    auto value = [&](int c) { return c < nx_ ? x_now[c] : y[c - nx_]; };
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nm);
    std::vector<Eigen::Triplet<double>> lower;
    auto rhs = [&](int ci, double bi) {
      if (ci < nx_ && local[ci] >= 0) b[local[ci]] += bi;
    };
    auto entry = [&](int ci, int cj, double a) {
      if (ci >= nx_ || local[ci] < 0) return;
      if (cj < nx_ && local[cj] >= 0) {
        if (local[cj] <= local[ci]) lower.emplace_back(local[ci], local[cj], a);
      } else {
        b[local[ci]] -= a * value(cj);  // a held column: its term moves to the right-hand side
      }
    };
    auto holds_moving = [&](const std::vector<Coef>& form) {
      for (const Coef& k : form)
        if (k.col < nx_ && local[k.col] >= 0) return true;
      return false;
    };
    FaceScratch scratch;
    for (int f = 0; f < m_.num_faces(); ++f) {
      bool touches = false;
      for (int c = 0; c < 3 && !touches; ++c) touches = holds_moving(wcoef_[L_.corner_wedge[3 * f + c]]);
      if (touches) face_terms(f, true, scratch, entry, rhs);
    }
    line_terms(true, entry, rhs, [&](int wedge) { return holds_moving(wcoef_[wedge]); });
    SpMat A(nm, nm);
    A.setFromTriplets(lower.begin(), lower.end());
    SparseCholesky solver;
    CholeskyOptions order;
    order.supernodal = true;
    if (!solver.analyze(A, order) || !solver.factorize(A)) return {};
    const Eigen::VectorXd xm = solver.solve(b);
    if (xm.size() != nm) return {};
    Eigen::VectorXd x = x_now;
    for (int c = 0; c < nx_; ++c)
      if (local[c] >= 0) x[c] = xm[local[c]];
    return x;
  }

  // Reduced problem on y: min yᵀSy − 2rᵀy.
  void schur(Eigen::MatrixXd* S, Eigen::VectorXd* r, const CancelToken* cancel) const {
    *S = Ayy_;
    *r = by_;
    if (ny_ == 0 || nx_ == 0) return;
    const Eigen::VectorXd u = solver_.solve(bx_);
    *r -= Axy_.transpose() * u;
    // S −= A_yx A_xx⁻¹ A_xy = Wᵀ W with W = L⁻¹ P A_xy: a sparse forward solve (each chain's
    // column only reaches its elimination-tree path), far cheaper than dense back-substitutions.
    const SpMat W = solver_.lower_solve(Axy_);
    *S -= Eigen::MatrixXd(SpMat(W.transpose() * W));
    check_cancel(cancel, "param");
    *S = 0.5 * (*S + S->transpose());
  }

  // r of schur() alone (S does not depend on the targets).
  Eigen::VectorXd schur_rhs() const {
    if (ny_ == 0 || nx_ == 0) return by_;
    return by_ - Axy_.transpose() * solver_.solve(bx_);
  }

  // Wedge values for z = [x; y].
  std::vector<Vec2> wedge_values(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const {
    std::vector<Vec2> out(wcoef_.size(), Vec2::Zero());
    for (size_t w = 0; w < wcoef_.size(); ++w)
      for (const Coef& k : wcoef_[w]) out[w] += k.v * (k.col < nx_ ? x[k.col] : y[k.col - nx_]);
    return out;
  }

  double energy(const std::vector<Vec2>& wv) const {
    double e = 0;
    for (int f = 0; f < m_.num_faces(); ++f) {
      const Eigen::Matrix2d G = jacobian(wv, f);
      e += geom_[f].area * (G - geom_[f].J).squaredNorm();
    }
    return e;
  }

  Eigen::Matrix2d jacobian(const std::vector<Vec2>& wv, int f) const {
    Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
    for (int c = 0; c < 3; ++c) {
      const Vec2& val = wv[L_.corner_wedge[3 * f + c]];
      G.row(0) += val.x() * geom_[f].grad[c].transpose();
      G.row(1) += val.y() * geom_[f].grad[c].transpose();
    }
    return G;
  }

  // B·J per face (q → plane), which is a rotation for a perfect map (scaled by the face's size).
  Eigen::Matrix2d plane_jacobian(const std::vector<Vec2>& wv, int f, double h) const {
    Eigen::Matrix2d B;
    B << 1.0, 0.5, 0.0, kSqrt3 / 2;
    return (size_.empty() ? h : h * size_[f]) * B * jacobian(wv, f);
  }

 private:
  struct FaceScratch {
    std::vector<int> cols;
    std::vector<std::array<Vec2, 2>> D;  // per local col: D_0[:,k], D_1[:,k]
  };

  // Face f's terms of the energy: entry(ci, cj, a) for both orders of every coupled pair of its
  // columns (with matrix), rhs(ci, b) for each of them.
  template <class Entry, class Rhs>
  void face_terms(int f, bool matrix, FaceScratch& s, Entry&& entry, Rhs&& rhs) const {
    const FaceGeom& g = geom_[f];
    s.cols.clear();
    for (int c = 0; c < 3; ++c)
      for (const Coef& k : wcoef_[L_.corner_wedge[3 * f + c]]) s.cols.push_back(k.col);
    std::sort(s.cols.begin(), s.cols.end());
    s.cols.erase(std::unique(s.cols.begin(), s.cols.end()), s.cols.end());
    const int nc = static_cast<int>(s.cols.size());
    s.D.assign(nc, {Vec2::Zero(), Vec2::Zero()});
    for (int c = 0; c < 3; ++c)
      for (const Coef& k : wcoef_[L_.corner_wedge[3 * f + c]]) {
        const int li = static_cast<int>(std::lower_bound(s.cols.begin(), s.cols.end(), k.col) - s.cols.begin());
        s.D[li][0] += k.v.x() * g.grad[c];
        s.D[li][1] += k.v.y() * g.grad[c];
      }
    const double w = weight_[f] * g.area;
    for (int i = 0; i < nc; ++i) {
      rhs(s.cols[i], w * (s.D[i][0].dot(g.J.row(0).transpose()) + s.D[i][1].dot(g.J.row(1).transpose())));
      for (int j = 0; j < nc && matrix; ++j) {
        // a and b decouple away from the cuts: keep the pattern sparse (and independent of
        // the weights, so that re-assemblies scatter into it).
        const double dd = s.D[i][0].dot(s.D[j][0]) + s.D[i][1].dot(s.D[j][1]);
        if (dd != 0) entry(s.cols[i], s.cols[j], w * dd);
      }
    }
  }

  // weight·(c·value(wedge) − target)² for every line term whose wedge `use` accepts, through
  // the same callbacks as face_terms.
  template <class Entry, class Rhs, class Use>
  void line_terms(bool matrix, Entry&& entry, Rhs&& rhs, Use&& use) const {
    for (const LineTerm& lt : lines_) {
      if (!use(lt.wedge)) continue;
      const std::vector<Coef>& form = wcoef_[lt.wedge];
      for (const Coef& i : form) {
        const double ci = lt.c.dot(i.v);
        if (ci == 0) continue;
        rhs(i.col, lt.weight * lt.target * ci);
        for (const Coef& j : form) {
          if (!matrix) break;
          const double a = lt.weight * ci * lt.c.dot(j.v);
          if (a != 0) entry(i.col, j.col, a);
        }
      }
    }
  }

  // The matrix from its triplets, and where each triplet's value lands in its value array.
  void set_pattern(const std::vector<Eigen::Triplet<double>>& tr, int cols, SpMat& A, std::vector<int>& slot) const {
    A.resize(nx_, cols);
    A.setFromTriplets(tr.begin(), tr.end());
    slot.resize(tr.size());
    for (size_t k = 0; k < tr.size(); ++k) {
      const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[tr[k].col()];
      const int* end = A.innerIndexPtr() + A.outerIndexPtr()[tr[k].col() + 1];
      slot[k] = int(std::lower_bound(begin, end, tr[k].row()) - A.innerIndexPtr());
    }
  }

  // Re-assembly into the pattern of the last set_pattern (the stiffening re-solves change the
  // weights only): the triplets' values summed in their order, as setFromTriplets sums
  // duplicates, at a fraction of its cost. False when the triplets are not that pattern's.
  static bool scatter(const std::vector<Eigen::Triplet<double>>& tr, SpMat& A, const std::vector<int>& slot) {
    if (slot.size() != tr.size() || A.nonZeros() == 0) return false;
    const int* inner = A.innerIndexPtr();
    const int* outer = A.outerIndexPtr();
    for (size_t k = 0; k < tr.size(); ++k)
      if (inner[slot[k]] != tr[k].row() || slot[k] < outer[tr[k].col()] || slot[k] >= outer[tr[k].col() + 1])
        return false;
    double* value = A.valuePtr();
    std::fill(value, value + A.nonZeros(), 0.0);
    for (size_t k = 0; k < tr.size(); ++k) value[slot[k]] += tr[k].value();
    return true;
  }

  const TriMesh& m_;
  const TriTopology& t_;
  const CutLayout& L_;
  int nx_, ny_;
  std::vector<FaceGeom> geom_;
  std::vector<std::vector<Coef>> wcoef_;
  std::vector<double> weight_;
  std::vector<LineTerm> lines_;
  std::vector<double> size_;  // #F factor on h (the targets'), empty = uniform
  SpMat Axx_, Axy_;
  std::vector<int> xx_slot_, xy_slot_;  // set_pattern's
  Eigen::MatrixXd Ayy_;
  Eigen::VectorXd bx_, by_;
  SparseCholesky solver_;
  bool analyzed_ = false;
};

int count_flips(const TriMesh& m, const std::vector<std::array<Vec2, 3>>& uv) {
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Vec2 a = uv[f][1] - uv[f][0], b = uv[f][2] - uv[f][0];
    if (!(a.x() * b.y() - a.y() * b.x() > 0)) ++n;
  }
  return n;
}

// One lattice cell covers h²·√3/2 of q-area, so the output has about q-area / that many faces
// (boundary cells are clipped, never added). Checked before the solve, in O(1).
void check_output_size(double qarea, double h, const ParamOptions& opt) {
  const double cell = h * h * kSqrt3 / 2;
  const double estimate = qarea / cell;
  if (opt.max_cells <= 0 || estimate <= double(opt.max_cells)) return;
  std::ostringstream m;
  m.precision(3);
  if (opt.hex_size > 0) {
    // D = 2h/√3 with h·h·√3/2 = q-area / max_cells; 0.1 % up so the suggestion itself passes.
    const double d_min = 1.001 * 2 / kSqrt3 * std::sqrt(qarea / (double(opt.max_cells) * kSqrt3 / 2)) * opt.model_scale;
    m << "param: hex_size " << opt.hex_size * opt.model_scale << " would make about " << std::llround(estimate)
      << " faces, more than max_output_faces " << opt.max_cells << "; the smallest hex_size allowed for this mesh is "
      << d_min;
    throw OutputTooLarge(m.str(), "params.hex_size");
  }
  m << "param: target_faces " << std::llround(estimate) << " is more than max_output_faces " << opt.max_cells
    << "; use target_faces <= " << opt.max_cells;
  throw OutputTooLarge(m.str(), "params.target_faces");
}

// Lattice spacing h (center to center) in q-units, from hex_size or the wanted face count.
double lattice_spacing(const CurvatureShape& shape, const ParamOptions& opt, int nf, double* qarea_out) {
  double qarea = 0;
  for (int f = 0; f < nf; ++f) qarea += shape.area[f];
  double h;
  if (opt.hex_size > 0) {
    h = opt.hex_size * kSqrt3 / 2;
  } else {
    const double n = opt.target_faces > 0 ? opt.target_faces : std::max(1.0, 0.4 * nf);
    h = std::sqrt(qarea / (n * kSqrt3 / 2));
  }
  if (!(h > 0) || !std::isfinite(h)) throw InvalidInput("param: lattice spacing is not positive");
  *qarea_out = qarea;
  return h;
}

// q-area counted with the size field: a face of factor s holds 1 / s² as many cells.
double field_area(const CurvatureShape& shape, const std::vector<double>& size, double floor = 0) {
  double a = 0;
  for (size_t f = 0; f < size.size(); ++f) {
    const double s = std::max(size[f], floor);
    a += shape.area[f] / (s * s);
  }
  return a;
}

// Smallest factor floor φ with field_area(max(s, φ)) ≤ `area` (bisection; field_area falls as φ grows).
double size_floor_for(const CurvatureShape& shape, const std::vector<double>& size, double area) {
  double lo = *std::min_element(size.begin(), size.end()), hi = 1;
  while (field_area(shape, size, hi) > area) hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (field_area(shape, size, mid) > area ? lo : hi) = mid;
  }
  return hi;
}

// With a size field: h from hex_size, or from the face target counted with the wanted factors;
// then the factors clamped to the hex-size bounds at that h (a bound wins over the face target),
// and raised to the floor that keeps the cells under max_cells. Refuses as check_output_size
// does when even the global size (floor 1) is too fine.
double plan_cell_sizes(const CurvatureShape& shape, const ParamOptions& opt, int nf, std::vector<double>& size,
                       double* qarea_out, ParamReport& rep) {
  double qarea = 0;
  for (int f = 0; f < nf; ++f) qarea += shape.area[f];
  *qarea_out = qarea;
  const double n = opt.target_faces > 0 ? opt.target_faces : std::max(1.0, 0.4 * nf);
  const double h = opt.hex_size > 0 ? opt.hex_size * kSqrt3 / 2 : std::sqrt(field_area(shape, size) / (n * kSqrt3 / 2));
  if (opt.max_hex_size > 0 || opt.min_hex_size > 0) {
    const double D = 2 * h / kSqrt3;
    const double lo = opt.min_hex_size > 0 ? opt.min_hex_size / D : 0;
    const double hi = opt.max_hex_size > 0 ? opt.max_hex_size / D : std::numeric_limits<double>::infinity();
    for (double& s : size) {
      const double c = std::min(std::max(s, lo), hi);
      rep.size_limited_faces += c != s;
      s = c;
    }
  }
  if (!(h > 0) || !std::isfinite(h)) throw InvalidInput("param: lattice spacing is not positive");
  const double cell = h * h * kSqrt3 / 2;
  if (opt.max_cells > 0 && field_area(shape, size) / cell > double(opt.max_cells)) {
    const double floor = size_floor_for(shape, size, double(opt.max_cells) * cell);
    if (floor > 1) check_output_size(field_area(shape, size, 1.0), h, opt);  // throws: the global size is too fine
    for (double& s : size) s = std::max(s, floor);
    rep.size_floor = floor;
  }
  return h;
}

// Numbering of the integer unknowns: two per cut chain (its translation t), then two per
// singular vertex (its lattice point), singular vertices sorted by id.
struct IntegerUnknowns {
  int nC = 0;
  std::vector<int> sing_index;  // #V position among the singular vertices, −1 if regular
  std::vector<int> singular;    // the singular vertices, ascending
  int t(int c, int j) const { return 2 * c + j; }
  int s(int v, int j) const { return 2 * nC + 2 * sing_index[v] + j; }
};

// Closure constraints, leaves first along a spanning forest of the chain graph rooted at
// nodes that absorb their constraint (boundary nodes; singular nodes whose I − R^K is
// unimodular): pivoting on the chain towards the root keeps every pivot ±1.
void add_closure_constraints(const TriTopology& t, const CutLayout& L, const IntegerUnknowns& U,
                             IntegerSpace& Z) {
  const int nv = static_cast<int>(L.singular.size()), nC = U.nC;
  std::vector<std::vector<int>> node_chains(nv);
  for (int c = 0; c < nC; ++c) {
    node_chains[L.chains[c].v0].push_back(c);
    if (L.chains[c].v1 != L.chains[c].v0) node_chains[L.chains[c].v1].push_back(c);
  }
  std::vector<int> closure_of(nv, -1);
  for (size_t i = 0; i < L.closures.size(); ++i) closure_of[L.closures[i].vertex] = static_cast<int>(i);
  std::vector<int> order, parent_chain(nv, -1);
  std::vector<uint8_t> seen(nv, 0);
  auto bfs = [&](std::vector<int> roots) {
    size_t qi = order.size();
    for (int r : roots) seen[r] = 1, order.push_back(r);
    for (; qi < order.size(); ++qi) {
      const int v = order[qi];
      for (int c : node_chains[v]) {
        const int w = L.chains[c].v0 == v ? L.chains[c].v1 : L.chains[c].v0;
        if (seen[w]) continue;
        seen[w] = 1;
        parent_chain[w] = c;
        order.push_back(w);
      }
    }
  };
  {
    std::vector<int> roots;
    for (int v = 0; v < nv; ++v) {
      if (node_chains[v].empty()) continue;
      const int K = closure_of[v] >= 0 ? L.closures[closure_of[v]].K : 0;
      if (t.is_boundary_vertex[v] || (L.singular[v] && (K == 1 || K == 5))) roots.push_back(v);
    }
    bfs(roots);
    for (int v = 0; v < nv; ++v)
      if (!node_chains[v].empty() && !seen[v]) bfs({v});
  }
  auto add_closure = [&](const Closure& cl, const std::vector<int>& preferred) {
    const Mat2i IK = Mat2i::Identity() - lattice_rotation(cl.K);
    for (int i = 0; i < 2; ++i) {
      IntRow row;
      if (L.singular[cl.vertex])
        for (int j = 0; j < 2; ++j)
          if (IK(i, j)) row.emplace_back(U.s(cl.vertex, j), IK(i, j));
      for (const auto& [c, M] : cl.terms)
        for (int j = 0; j < 2; ++j)
          if (M(i, j)) row.emplace_back(U.t(c, j), -M(i, j));
      std::sort(row.begin(), row.end());
      Z.add_constraint(row, preferred);
    }
  };
  std::vector<uint8_t> closure_done(L.closures.size(), 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int v = *it;
    if (closure_of[v] < 0) continue;
    std::vector<int> pref;
    if (parent_chain[v] >= 0) pref = {U.t(parent_chain[v], 0), U.t(parent_chain[v], 1)};
    else if (L.singular[v]) pref = {U.s(v, 0), U.s(v, 1)};
    add_closure(L.closures[closure_of[v]], pref);
    closure_done[closure_of[v]] = 1;
  }
  for (size_t i = 0; i < L.closures.size(); ++i)  // vertices inside chains: rows are empty
    if (!closure_done[i] && (!L.closures[i].terms.empty() || L.singular[L.closures[i].vertex]))
      add_closure(L.closures[i], {});
}

// Gauge: remove the translation symmetry without over-constraining the integers. Per component
// one singular vertex is fixed at (0, 0), else the translation of one rotating chain, else one
// regular vertex is pinned (returned, #V).
std::vector<uint8_t> fix_gauge(const TriMesh& m, const CutLayout& L, const IntegerUnknowns& U,
                               IntegerSpace& Z) {
  const int nv = m.num_vertices(), nf = m.num_faces(), nC = U.nC;
  std::vector<int> comp_of_vertex(nv, -1);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) comp_of_vertex[m.F[f][i]] = L.face_component[f];
  std::vector<int> comp_sing(L.num_components, -1), comp_rot_chain(L.num_components, -1),
      comp_vertex(L.num_components, -1);
  for (int v : U.singular)
    if (comp_sing[comp_of_vertex[v]] < 0) comp_sing[comp_of_vertex[v]] = v;
  for (int c = 0; c < nC; ++c) {
    const int cp = comp_of_vertex[L.chains[c].v0];
    if (L.chains[c].k != 0 && comp_rot_chain[cp] < 0) comp_rot_chain[cp] = c;
  }
  for (int v = 0; v < nv; ++v)
    if (comp_of_vertex[v] >= 0 && !L.singular[v] && comp_vertex[comp_of_vertex[v]] < 0)
      comp_vertex[comp_of_vertex[v]] = v;
  std::vector<uint8_t> pinned(nv, 0);
  for (int c = 0; c < L.num_components; ++c) {
    if (comp_sing[c] >= 0) {
      for (int j = 0; j < 2; ++j) Z.add_constraint({{U.s(comp_sing[c], j), 1}});
    } else if (comp_rot_chain[c] >= 0) {
      for (int j = 0; j < 2; ++j) Z.add_constraint({{U.t(comp_rot_chain[c], j), 1}});
    } else if (comp_vertex[c] >= 0) {
      pinned[comp_vertex[c]] = 1;
    }
  }
  return pinned;
}

// Per vertex (#V), the lattice offset where the gauge pinned a regular vertex: there no chain
// rotates, so every wedge is its vertex's value plus integer translations, and moving all of
// them by one vector keeps the seams exact and the energy as it was. Empty without an offset.
std::vector<Vec2> lattice_shift(const TriMesh& m, const CutLayout& L, const std::vector<uint8_t>& pinned,
                                const ParamOptions& opt) {
  if (opt.lattice_offset_a == 0 && opt.lattice_offset_b == 0) return {};
  const double inv = 1.0 / opt.snap;
  const Vec2 offset(std::round(opt.lattice_offset_a * inv) * opt.snap, std::round(opt.lattice_offset_b * inv) * opt.snap);
  const int nv = m.num_vertices();
  std::vector<int> comp_of_vertex(nv, -1);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) comp_of_vertex[m.F[f][i]] = L.face_component[f];
  std::vector<uint8_t> free_comp(L.num_components, 0);
  for (int v = 0; v < nv; ++v)
    if (pinned[v] && comp_of_vertex[v] >= 0) free_comp[comp_of_vertex[v]] = 1;
  for (const WedgeForm& wf : L.wedges)  // a turned wedge would not move by the same vector
    if (wf.K % 6 != 0 && comp_of_vertex[wf.vertex] >= 0) free_comp[comp_of_vertex[wf.vertex]] = 0;
  std::vector<Vec2> shift(nv, Vec2::Zero());
  for (int v = 0; v < nv; ++v)
    if (comp_of_vertex[v] >= 0 && free_comp[comp_of_vertex[v]]) shift[v] = offset;
  return shift;
}

// The integer unknowns: the relaxed optimum (for the report) and the greedy MIQ rounding of the
// Schur-reduced system.
// `pinned_by_singularities`: the rounding alternative applies (ParamOptions::rounding_flip).
Eigen::VectorXd round_integers(Problem& P, int ny, bool pinned_by_singularities, const ParamOptions& opt,
                               const CancelToken* cancel, StageProgress& progress, ParamReport& rep) {
  check_cancel(cancel, "param");
  Eigen::MatrixXd S;
  Eigen::VectorXd r;
  P.schur(&S, &r, cancel);
  progress(0.4);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(ny);
  if (ny > 0) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
    const Eigen::VectorXd y_relaxed = ldlt.solve(r);
    rep.energy_relaxed = P.energy(P.wedge_values(P.solve_x(y_relaxed), y_relaxed));
    int steps = 0;
    const std::vector<long long> yi =
        greedy_round(S, r, opt.max_rounding_steps, &steps, [&](double f) { progress(0.4, 0.8, f); },
                     pinned_by_singularities ? opt.rounding_flip : -1);
    for (int i = 0; i < ny; ++i) y[i] = double(yi[i]);
    rep.rounding_iterations = steps;
  }
  rep.num_integer_unknowns = ny;
  return y;
}

// Whether triangle f's wedge values have signed area ≤ 0 (folded or collapsed).
bool folded(const CutLayout& L, const std::vector<Vec2>& vals, int f) {
  const Vec2 a = vals[L.corner_wedge[3 * f + 1]] - vals[L.corner_wedge[3 * f]];
  const Vec2 b = vals[L.corner_wedge[3 * f + 2]] - vals[L.corner_wedge[3 * f]];
  return !(a.x() * b.y() - a.y() * b.x() > 0);
}

int count_wedge_flips(const CutLayout& L, const std::vector<Vec2>& vals, int nf) {
  int n = 0;
  for (int f = 0; f < nf; ++f) n += folded(L, vals, f);
  return n;
}

// Vertices of the triangles folded in `wv`, grown by `rings` rings of faces.
std::vector<uint8_t> around_flips(const TriMesh& m, const CutLayout& L, const std::vector<Vec2>& wv, int rings) {
  std::vector<uint8_t> near(m.num_vertices(), 0);
  for (int f = 0; f < m.num_faces(); ++f)
    if (folded(L, wv, f)) near[m.F[f][0]] = near[m.F[f][1]] = near[m.F[f][2]] = 1;
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<uint8_t> grown = near;
    for (const auto& F : m.F)
      if (near[F[0]] || near[F[1]] || near[F[2]]) grown[F[0]] = grown[F[1]] = grown[F[2]] = 1;
    near = std::move(grown);
  }
  return near;
}

// The x columns (#x) of the vertices within `rings` rings of faces of a folded triangle; empty
// when that is half the unknowns or more (then the whole map is re-solved).
std::vector<uint8_t> columns_around_flips(const TriMesh& m, const CutLayout& L, const std::vector<Vec2>& wv,
                                          const std::vector<int>& xcol, int nx, int rings) {
  constexpr double kMaxLocalShare = 0.5;
  const std::vector<uint8_t> near = around_flips(m, L, wv, rings);
  std::vector<uint8_t> moving(nx, 0);
  int count = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (near[v] && xcol[v] >= 0) moving[xcol[v]] = moving[xcol[v] + 1] = 1, count += 2;
  if (count >= kMaxLocalShare * nx) moving.clear();
  return moving;
}

// Stiffening: raise the weight of distorted and flipped faces and re-solve the continuous part
// around the flips (the rest of the map held); x and wv are replaced whenever a re-solve has
// fewer flips.
void stiffen(const TriMesh& m, Problem& P, const CutLayout& L, const std::vector<int>& xcol, const ParamOptions& opt,
             int nx, double h, const Eigen::VectorXd& y, const CancelToken* cancel, StageProgress& progress,
             Eigen::VectorXd& x, std::vector<Vec2>& wv, ParamReport& rep) {
  // A stiffened face sheds its distortion over a few rings: 12 removed as many flips as a
  // re-solve of the whole map on every mesh tried (fertility 5 → 4, a 50k-triangle mesh 12 → 1)
  // and more on a 200k one (117 → 98 against 101); 4 rings left 176 there. The local system is
  // assembled and factorised in a fraction of the whole one's time (0.01 s against 0.11 s at 50k).
  constexpr int kRings = 12;
  const int nf = m.num_faces();
  int flips = count_wedge_flips(L, wv, nf);
  if (!(opt.stiffening && flips > 0 && nx > 0)) return;
  std::vector<double>& w = P.weights();
  for (int it = 0; it < opt.stiffening_iterations && flips > 0; ++it) {
    for (int f = 0; f < nf; ++f) {
      double s1, s2;
      sv2(P.plane_jacobian(wv, f, h), &s1, &s2);
      const double d = s2 <= 0 ? 5.0 : std::min(5.0, std::abs(s1 - 1) + std::abs(s2 - 1));
      w[f] += d;
    }
    const std::vector<uint8_t> moving = columns_around_flips(m, L, wv, xcol, nx, kRings);
    Eigen::VectorXd x2;
    if (!moving.empty()) x2 = P.solve_x_around(y, x, moving);
    if (x2.size() != nx) {
      P.assemble();
      P.factorize();
      x2 = P.solve_x(y);
    }
    std::vector<Vec2> wv2 = P.wedge_values(x2, y);
    const int f2 = count_wedge_flips(L, wv2, nf);
    rep.stiffening_iterations = it + 1;
    rep.stiffened_unknowns = moving.empty() ? nx : int(std::count(moving.begin(), moving.end(), uint8_t(1)));
    // A re-solve that removes no flip ends it: the remaining flips sit at pinned singularities.
    if (!(f2 < flips)) break;
    x = x2, wv = std::move(wv2), flips = f2;
    check_cancel(cancel, "param");
    progress(0.8, 0.95, double(it + 1) / opt.stiffening_iterations);
  }
}

// Exactly seamless output: snap the base values to the dyadic grid, then evaluate every wedge
// through its integer-affine form (exact in double precision). Fills res.uv; returns the wedge
// values and, in *tchain, each chain's integer translation.
std::vector<Vec2> exact_wedge_values(const CutLayout& L, const IntegerSpace& Z, const IntegerUnknowns& U,
                                     const std::vector<int>& xcol, const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& y, double snap_grid, const std::vector<Vec2>& shift,
                                     std::vector<Vec2>* tchain, ParamResult& res) {
  const int nv = static_cast<int>(L.singular.size()), nf = static_cast<int>(res.uv.size()), nC = U.nC;
  const double inv = 1.0 / snap_grid;
  auto snap = [&](double a) { return std::round(a * inv) * snap_grid; };
  auto int_value = [&](int unknown) {
    long long s = 0;
    for (const auto& [yy, c] : Z.expression(unknown)) s += c * static_cast<long long>(y[yy]);
    return s;
  };
  tchain->resize(nC);
  for (int c = 0; c < nC; ++c)
    (*tchain)[c] = Vec2(double(int_value(U.t(c, 0))), double(int_value(U.t(c, 1))));
  std::vector<Vec2> base(nv, Vec2::Zero());
  for (int v = 0; v < nv; ++v) {
    if (L.singular[v]) base[v] = Vec2(double(int_value(U.s(v, 0))), double(int_value(U.s(v, 1))));
    else if (xcol[v] >= 0) base[v] = Vec2(snap(x[xcol[v]]), snap(x[xcol[v] + 1]));
    if (!shift.empty()) base[v] += shift[v];  // dyadic: the sums stay exact
    if (std::abs(base[v].x()) > 1e9 || std::abs(base[v].y()) > 1e9)
      throw SolverError("param: vertex " + std::to_string(v) + " maps far outside the lattice range");
  }
  std::vector<Vec2> exact(L.wedges.size());
  for (size_t wi = 0; wi < L.wedges.size(); ++wi) {
    const WedgeForm& wf = L.wedges[wi];
    Vec2 val = lattice_rotation(wf.K).cast<double>() * base[wf.vertex];
    for (const auto& [c, M] : wf.terms) val += M.cast<double>() * (*tchain)[c];
    exact[wi] = val;
  }
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) res.uv[f][i] = exact[L.corner_wedge[3 * f + i]];
  return exact;
}

// Transitions for both half-edges of every cut edge, and the seam residual they leave (0).
void store_transitions(const TriTopology& t, const CutLayout& L, const std::vector<Vec2>& tchain,
                       ParamResult& res) {
  const int nf = static_cast<int>(res.uv.size()), ne = t.num_edges();
  for (int e = 0; e < ne; ++e) res.is_cut[e] = L.is_cut[e];
  double seam = 0;
  for (int hh = 0; hh < 3 * nf; ++hh) {
    const int o = t.opposite[hh];
    if (o < 0 || !L.is_cut[t.edge_of[hh]]) continue;
    int k;
    Mat2i Sm;
    halfedge_transition(L, hh, &k, &Sm);
    const Vec2 tv = Sm.cast<double>() * tchain[L.edge_chain_of_halfedge[hh]];
    if (std::abs(tv.x()) > 2e9 || std::abs(tv.y()) > 2e9)
      throw SolverError("param: translation out of range at half-edge " + std::to_string(hh));
    res.rotation[hh] = k;
    res.translation[hh] = Vec2i(int(tv.x()), int(tv.y()));
    const Eigen::Matrix2d R = lattice_rotation(k).cast<double>();
    const int f = face_of(hh), g = face_of(o), i = corner_of(hh), j = corner_of(o);
    seam = std::max(seam, (R * res.uv[f][i] + tv - res.uv[g][(j + 1) % 3]).norm());
    seam = std::max(seam, (R * res.uv[f][(i + 1) % 3] + tv - res.uv[g][j]).norm());
  }
  res.report.seam_residual = seam;
  for (int e = 0; e < ne; ++e) res.report.num_cut_edges += L.is_cut[e];
}

// Flips and distortion of the final (exact) map.
void report_distortion(const TriMesh& m, const CurvatureShape& shape, const Problem& P,
                       const std::vector<Vec2>& exact, double h, ParamResult& res) {
  res.report.flipped_triangles = count_flips(m, res.uv);
  double dsum = 0, asum = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    double s1, s2;
    sv2(P.plane_jacobian(exact, f, h), &s1, &s2);
    if (!(s2 > 0)) continue;
    const double d = s1 / s2;
    res.report.max_distortion = std::max(res.report.max_distortion, d);
    dsum += std::min(d, kDistortionCap) * shape.area[f];
    asum += shape.area[f];
  }
  res.report.mean_distortion = asum > 0 ? dsum / asum : 0;
}

// Lattice lines for the marked edges (features, the boundary): in the chart of the edge's face,
// the line family along which the edge runs (the c with the smallest |c·Δ|) and the nearest
// half-integer of c at the edge's midpoint — the line between two rows of cells, so the cells
// on either side are cut only at their tips. An edge the rows cross at 30° (kZigzagLine) goes
// onto the nearest line through cell centres of the family perpendicular to a row (c·(a, b) an
// integer): the cells along it alternate, halves and whole cells. Each endpoint is pulled onto
// it with a weight two orders above a face's own stiffness. The lines are the moved lattice's
// (`shift`, #V or empty: lattice_shift), their targets in the unmoved values `wv`.
std::vector<LineTerm> lattice_line_terms(const TriMesh& m, const TriTopology& t, const CutLayout& L,
                                         const std::vector<uint8_t>& line_edges,
                                         const std::vector<Vec2>& wv, const std::vector<Vec2>& shift) {
  constexpr double kLineWeight = 100;
  const Vec2 rows[3] = {Vec2(0, 1), Vec2(1, 0), Vec2(1, 1)};
  // Normals of the lines at 90° to the rows along (1, 0), (0, 1) and (1, -1) (the lattice point
  // a·u + b·v, u and v at 60°): lines along (1, 1), (-1, 2) and (-2, 1).
  const Vec2 zigzags[3] = {Vec2(1, -1), Vec2(2, 1), Vec2(1, 2)};
  std::vector<LineTerm> terms;
  for (int h = 0; h < 3 * m.num_faces(); ++h) {
    const uint8_t kind = line_edges[t.edge_of[h]];
    if (!kind) continue;
    if (t.opposite[h] >= 0 && t.opposite[h] < h) continue;  // once per edge, from its first side
    const int f = face_of(h), i = corner_of(h);
    const int w0 = L.corner_wedge[3 * f + i], w1 = L.corner_wedge[3 * f + (i + 1) % 3];
    const Vec2 d = wv[w1] - wv[w0];
    const Vec2* families = kind == kZigzagLine ? zigzags : rows;
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(families[k].normalized().dot(d)) < std::abs(families[best].normalized().dot(d))) best = k;
    const Vec2 c = families[best];
    const double moved = shift.empty() ? 0.0 : c.dot(shift[L.wedges[w0].vertex]);
    double mid = 0.5 * c.dot(wv[w0] + wv[w1]);
    if (!shift.empty()) mid += moved;
    double target = kind == kZigzagLine ? std::round(mid) : std::floor(mid) + 0.5;
    if (!shift.empty()) target -= moved;
    terms.push_back({w0, c, target, kLineWeight});
    terms.push_back({w1, c, target, kLineWeight});
  }
  return terms;
}

// The re-solve with the marked edges on lattice lines. Where it folds triangles (a line meeting a
// singularity or a corner at an angle the lattice cannot follow) the lines around them are let go
// and it is solved once more; if that still folds more than the plain map, the plain map stays.
void hold_lines(const TriMesh& m, const TriTopology& t, const CutLayout& L, const std::vector<uint8_t>& line_edges,
                const std::vector<Vec2>& shift, const Eigen::VectorXd& y, Problem& P, Eigen::VectorXd& x,
                std::vector<Vec2>& wv, ParamReport& rep) {
  std::vector<LineTerm> terms = lattice_line_terms(m, t, L, line_edges, wv, shift);
  const int flips_plain = count_wedge_flips(L, wv, m.num_faces());
  for (int attempt = 0; attempt < 2 && !terms.empty(); ++attempt) {
    P.set_line_terms(terms);
    P.assemble();
    P.factorize();
    const Eigen::VectorXd x_lines = P.solve_x(y);
    std::vector<Vec2> wv_lines = P.wedge_values(x_lines, y);
    if (count_wedge_flips(L, wv_lines, m.num_faces()) <= flips_plain) {
      x = x_lines, wv = std::move(wv_lines);
      rep.num_line_edges = int(terms.size() / 2);
      return;
    }
    const std::vector<uint8_t> near = around_flips(m, L, wv_lines, 2);
    std::erase_if(terms, [&](const LineTerm& lt) { return near[L.wedges[lt.wedge].vertex] != 0; });
  }
  P.set_line_terms({});
  P.assemble();
  P.factorize();
  rep.num_line_edges = 0;
}

// A fixed direction field cannot change its spacing without shear, so the Poisson fit of a size
// field lands between the targets and the global size. A few re-solves of the relaxed problem
// (same factorisations, new right-hand side) move each face's target by the ratio of wanted to
// achieved spacing (smoothed over its neighbours) until the relaxed cells have the wanted size.
// Spacings are compared with the uniform map's, so factors of 1 leave the map as it was.
void fit_size_targets(Problem& P, const TriTopology& t, const std::vector<double>& wanted, const CancelToken* cancel) {
  constexpr int kIterations = 4;
  const int nf = static_cast<int>(wanted.size());
  Eigen::MatrixXd S;
  Eigen::VectorXd r;
  P.schur(&S, &r, cancel);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  // log of each face's relaxed cell spacing (up to a constant), or NaN where it is flipped
  auto log_spacing = [&](std::vector<double>& out) {
    const Eigen::VectorXd rhs = P.schur_rhs();
    const Eigen::VectorXd y = P.ny() > 0 ? Eigen::VectorXd(ldlt.solve(rhs)) : Eigen::VectorXd();
    const std::vector<Vec2> wv = P.wedge_values(P.solve_x(y), y);
    for (int f = 0; f < nf; ++f) {
      const double det = P.jacobian(wv, f).determinant();
      out[f] = det > 0 ? -0.5 * std::log(det) : std::numeric_limits<double>::quiet_NaN();
    }
  };
  std::vector<double> target = P.size(), uniform(nf), ratio(nf);
  P.rescale_targets(std::vector<double>(nf, 1.0));
  P.assemble(false);
  log_spacing(uniform);
  P.rescale_targets(target);
  P.assemble(false);
  for (int it = 0; it < kIterations; ++it) {
    log_spacing(ratio);
    for (int f = 0; f < nf; ++f)  // log(wanted / achieved), relative to the uniform map
      ratio[f] = std::isfinite(ratio[f]) && std::isfinite(uniform[f]) ? std::log(wanted[f]) + uniform[f] - ratio[f] : 0.0;
    for (int f = 0; f < nf; ++f) {
      double sum = ratio[f];
      int n = 1;
      for (int i = 0; i < 3; ++i)
        if (const int o = t.opposite[3 * f + i]; o >= 0) sum += ratio[o / 3], ++n;
      const double step = std::exp(std::clamp(sum / n, -0.7, 0.7));
      target[f] = std::clamp(target[f] * step, wanted[f] / 4, wanted[f] * 4);
    }
    P.rescale_targets(target);
    P.assemble(false);
    check_cancel(cancel, "param");
  }
}

}  // namespace

ParamResult compute_seamless_param(const TriMesh& m, const TriTopology& t,
                                   const MetricResult& metric, const CurvatureShape& shape,
                                   const FieldResult& field, const ParamOptions& opt,
                                   const CancelToken* cancel, const ProgressCallback& progress_callback,
                                   const std::vector<uint8_t>* line_edges) {
  StageProgress progress(progress_callback, "param");
  const int nf = m.num_faces(), nv = m.num_vertices(), ne = t.num_edges();
  if (shape.q.size() != size_t(nf) || shape.area.size() != size_t(nf))
    throw InvalidInput("param: curvature shape has " + std::to_string(shape.q.size()) +
                       " faces, mesh has " + std::to_string(nf));
  check_options(opt);
  ParamResult res;
  res.rotation.assign(3 * nf, 0);
  res.translation.assign(3 * nf, Vec2i::Zero());
  res.is_cut.assign(ne, 0);
  res.uv.assign(nf, {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()});
  if (nf == 0) return res;

  double qarea = 0;
  std::vector<double> size = opt.face_size;
  if (!size.empty() && size.size() != size_t(nf))
    throw InvalidInput("param: face_size has " + std::to_string(size.size()) + " values, mesh has " +
                       std::to_string(nf) + " faces");
  const double h = size.empty() ? lattice_spacing(shape, opt, nf, &qarea)
                                : plan_cell_sizes(shape, opt, nf, size, &qarea, res.report);
  res.report.h = h;
  if (size.empty()) check_output_size(qarea, h, opt);

  const CutLayout L = compute_cut_layout(m, t, field);
  check_cancel(cancel, "param");
  progress(0.1);
  IntegerUnknowns U;
  U.nC = static_cast<int>(L.chains.size());
  U.sing_index.assign(nv, -1);
  for (int v = 0; v < nv; ++v)
    if (L.singular[v]) {
      U.sing_index[v] = static_cast<int>(U.singular.size());
      U.singular.push_back(v);
      res.singularities.push_back({v, L.index_sixths[v]});
    }
  const int nS = static_cast<int>(U.singular.size());
  IntegerSpace Z(2 * U.nC + 2 * nS);
  add_closure_constraints(t, L, U, Z);
  const std::vector<uint8_t> pinned = fix_gauge(m, L, U, Z);
  const std::vector<Vec2> shift = lattice_shift(m, L, pinned, opt);
  Z.finalize();
  const int ny = Z.num_free();

  std::vector<int> xcol(nv, -1);
  int nx = 0;
  for (int v = 0; v < nv; ++v)
    if (t.vertex_halfedge[v] >= 0 && !L.singular[v] && !pinned[v]) xcol[v] = nx, nx += 2;

  Problem P(m, t, shape, L, Z, U.sing_index, xcol, nx, h, size);
  P.assemble();
  P.factorize();
  if (!size.empty()) fit_size_targets(P, t, size, cancel);
  progress(0.25);
  const Eigen::VectorXd y = round_integers(P, ny, nS > 0, opt, cancel, progress, res.report);
  check_cancel(cancel, "param");
  Eigen::VectorXd x = P.solve_x(y);
  std::vector<Vec2> wv = P.wedge_values(x, y);
  if (ny == 0) res.report.energy_relaxed = P.energy(wv);
  res.report.energy_rounded = P.energy(wv);
  if (line_edges && !line_edges->empty()) hold_lines(m, t, L, *line_edges, shift, y, P, x, wv, res.report);
  stiffen(m, P, L, xcol, opt, nx, h, y, cancel, progress, x, wv, res.report);

  std::vector<Vec2> tchain;
  const std::vector<Vec2> exact = exact_wedge_values(L, Z, U, xcol, x, y, opt.snap, shift, &tchain, res);
  store_transitions(t, L, tchain, res);
  res.report.num_chains = U.nC;
  res.report.num_singularities = nS;
  report_distortion(m, shape, P, exact, h, res);
  (void)metric;
  return res;
}

}  // namespace dupin
