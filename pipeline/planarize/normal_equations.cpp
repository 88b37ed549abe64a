// Normal equations of guided projection: fixed-pattern assembly and CHOLMOD Cholesky (see
// normal_equations.h).

#include "planarize/normal_equations.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <mutex>
#include <string>

#include "core/errors.h"

namespace dupin::planarize_detail {
namespace {
using SpMat = Eigen::SparseMatrix<double>;

}  // namespace

// Below this many unknowns Eigen's simplicial LDLᵀ (AMD ordering) beats CHOLMOD, whose
// per-factorisation overhead dominates there (dome, 39k unknowns: 1.0 s against 1.5 s for the
// whole stage); above it CHOLMOD's METIS ordering and supernodes win (roof, 95k unknowns: 4.6 s
// against 6.3 s).
constexpr int kCholmodFromUnknowns = 60000;

struct NormalEquations::Factor {
  // CHOLMOD picks supernodal or simplicial by the factor's density.
  Eigen::CholmodDecomposition<SpMat, Eigen::Lower> cholmod;
  Eigen::SimplicialLDLT<SpMat, Eigen::Lower> simplicial;
  bool use_cholmod = false;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    if (use_cholmod) return cholmod.solve(b);
    return simplicial.solve(b);
  }
};

NormalEquations::NormalEquations(int unknowns, double max_flops)
    : n_(unknowns), max_flops_(max_flops), factor_(std::make_unique<Factor>()) {}
NormalEquations::~NormalEquations() = default;

void NormalEquations::build_pattern(const LeastSquaresRows& rows) {
  std::vector<Eigen::Triplet<double>> t;
  for (int r = 0; r < rows.rows(); ++r)
    for (int i = rows.row_begin[r]; i < rows.row_begin[r + 1]; ++i)
      for (int j = rows.row_begin[r]; j < rows.row_begin[r + 1]; ++j)
        if (rows.col[i] >= rows.col[j]) t.emplace_back(rows.col[i], rows.col[j], 0.0);
  for (int c = 0; c < n_; ++c) t.emplace_back(c, c, 0.0);
  A_.resize(n_, n_);
  A_.setFromTriplets(t.begin(), t.end());
  A_.makeCompressed();
  auto slot = [&](int row, int col) {
    const int* begin = A_.innerIndexPtr() + A_.outerIndexPtr()[col];
    const int* end = A_.innerIndexPtr() + A_.outerIndexPtr()[col + 1];
    return int(std::lower_bound(begin, end, row) - A_.innerIndexPtr());
  };
  pair_position_.clear();
  for (int r = 0; r < rows.rows(); ++r)
    for (int i = rows.row_begin[r]; i < rows.row_begin[r + 1]; ++i)
      for (int j = rows.row_begin[r]; j < rows.row_begin[r + 1]; ++j)
        if (rows.col[i] >= rows.col[j]) pair_position_.push_back(slot(rows.col[i], rows.col[j]));
  diagonal_position_.resize(n_);
  for (int c = 0; c < n_; ++c) diagonal_position_[c] = slot(c, c);
  has_pattern_ = true;
}

void NormalEquations::assemble(const LeastSquaresRows& rows, double eps2) {
  double* a = A_.valuePtr();
  std::fill(a, a + A_.nonZeros(), 0.0);
  size_t p = 0;
  for (int r = 0; r < rows.rows(); ++r)
    for (int i = rows.row_begin[r]; i < rows.row_begin[r + 1]; ++i)
      for (int j = rows.row_begin[r]; j < rows.row_begin[r + 1]; ++j)
        if (rows.col[i] >= rows.col[j]) a[pair_position_[p++]] += rows.val[i] * rows.val[j];
  for (int c = 0; c < n_; ++c) a[diagonal_position_[c]] += eps2;
}

Eigen::VectorXd NormalEquations::gradient(const LeastSquaresRows& rows) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n_);
  for (int r = 0; r < rows.rows(); ++r)
    for (int k = rows.row_begin[r]; k < rows.row_begin[r + 1]; ++k) g[rows.col[k]] += rows.val[k] * rows.rhs[r];
  return g;
}

void NormalEquations::factorize() {
  auto& F = *factor_;
  if (!has_factor_) F.use_cholmod = n_ >= kCholmodFromUnknowns;
  if (F.use_cholmod) {
    auto& llt = F.cholmod;
    if (!has_factor_) {
      // Nested dissection (METIS): less fill than AMD on surface meshes. METIS's random choices
      // are not isolated per call: concurrent requests got different orderings (and results that
      // differ in the last bits), so one analysis at a time keeps the pipeline deterministic.
      static std::mutex metis_mutex;
      const std::lock_guard<std::mutex> lock(metis_mutex);
      llt.cholmod().nmethods = 1;
      llt.cholmod().method[0].ordering = CHOLMOD_METIS;
      llt.analyzePattern(A_);
      if (max_flops_ > 0 && llt.cholmod().fl > max_flops_) throw SystemTooLarge(llt.cholmod().fl, llt.cholmod().lnz);
    }
    llt.factorize(A_);
    stats_.flops_per_factorization = llt.cholmod().fl;
    stats_.factor_nonzeros = llt.cholmod().lnz;
    if (llt.info() != Eigen::Success)
      throw SolverError("planarize: the guided-projection system (" + std::to_string(n_) +
                        " unknowns) could not be factorised");
  } else {
    auto& ldlt = F.simplicial;
    if (!has_factor_) ldlt.analyzePattern(A_);
    ldlt.factorize(A_);
    if (ldlt.info() != Eigen::Success)
      throw SolverError("planarize: the guided-projection system (" + std::to_string(n_) +
                        " unknowns) could not be factorised");
    // Flops of a left-looking factorisation, Σ (column count)², as CHOLMOD reports them; small
    // systems only come here, so the budget is checked after the (cheap) first factorisation.
    const auto& L = ldlt.matrixL().nestedExpression();
    double flops = 0;
    for (Eigen::Index j = 0; j < L.outerSize(); ++j) {
      const double c = double(L.outerIndexPtr()[j + 1] - L.outerIndexPtr()[j]) + 1;
      flops += c * c;
    }
    stats_.flops_per_factorization = flops;
    stats_.factor_nonzeros = double(L.nonZeros());
    if (!has_factor_ && max_flops_ > 0 && flops > max_flops_) throw SystemTooLarge(flops, double(L.nonZeros()));
  }
  has_factor_ = true;
  ++stats_.factorizations;
}

Eigen::VectorXd NormalEquations::solve(const LeastSquaresRows& rows, double damping) {
  if (!has_pattern_) build_pattern(rows);
  assemble(rows, damping * damping);
  const Eigen::VectorXd b = gradient(rows);
  factorize();
  return factor_->solve(b);
}

}  // namespace dupin::planarize_detail
