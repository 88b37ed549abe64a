// Normal equations of guided projection: fixed-pattern assembly and CHOLMOD Cholesky (see
// normal_equations.h).

#include "planarize/normal_equations.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <string>

#include "core/errors.h"

namespace dupin::planarize_detail {
namespace {
using SpMat = Eigen::SparseMatrix<double>;

}  // namespace

struct NormalEquations::Factor {
  // CHOLMOD picks supernodal or simplicial by the factor's density.
  Eigen::CholmodDecomposition<SpMat, Eigen::Lower> cholmod;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return cholmod.solve(b); }
};

NormalEquations::NormalEquations(int unknowns, double max_flops)
    : n_(unknowns), max_flops_(max_flops), factor_(std::make_unique<Factor>()) {}
NormalEquations::~NormalEquations() = default;

// Column by column (lower triangle): count, fill, then sort and deduplicate each short column;
// much cheaper than one sort of all pairs as triplets.
void NormalEquations::build_pattern(const LeastSquaresRows& rows) {
  auto for_each_pair = [&](auto&& visit) {
    for (int r = 0; r < rows.rows(); ++r)
      for (int i = rows.row_begin[r]; i < rows.row_begin[r + 1]; ++i)
        for (int j = rows.row_begin[r]; j < rows.row_begin[r + 1]; ++j)
          if (rows.col[i] >= rows.col[j]) visit(rows.col[i], rows.col[j]);
  };
  std::vector<int> start(n_ + 1, 0);
  for (int c = 0; c < n_; ++c) start[c + 1] = 1;  // the diagonal
  for_each_pair([&](int, int col) { ++start[col + 1]; });
  for (int c = 0; c < n_; ++c) start[c + 1] += start[c];
  std::vector<int> raw(static_cast<size_t>(start[n_]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int c = 0; c < n_; ++c) raw[fill[c]++] = c;
  for_each_pair([&](int row, int col) { raw[fill[col]++] = row; });
  std::vector<int> outer(n_ + 1, 0), inner;
  inner.reserve(raw.size());
  for (int c = 0; c < n_; ++c) {
    std::sort(raw.begin() + start[c], raw.begin() + start[c + 1]);
    const auto end = std::unique(raw.begin() + start[c], raw.begin() + start[c + 1]);
    inner.insert(inner.end(), raw.begin() + start[c], end);
    outer[c + 1] = int(inner.size());
  }
  const std::vector<double> zeros(inner.size(), 0.0);
  A_ = Eigen::Map<const SpMat>(n_, n_, outer[n_], outer.data(), inner.data(), zeros.data());
  A_.makeCompressed();
  auto slot = [&](int row, int col) {
    const int* begin = A_.innerIndexPtr() + A_.outerIndexPtr()[col];
    const int* end = A_.innerIndexPtr() + A_.outerIndexPtr()[col + 1];
    return int(std::lower_bound(begin, end, row) - A_.innerIndexPtr());
  };
  pair_position_.clear();
  pair_position_.reserve(raw.size());
  for_each_pair([&](int row, int col) { pair_position_.push_back(slot(row, col)); });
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
  auto& llt = factor_->cholmod;
  if (!has_factor_) {
    // AMD: a system lives for one to three steps (the unknowns shrink as faces become flat), so
    // an analysis of tens of milliseconds beats METIS's (a third of a second on the dome) and
    // its slightly smaller fill.
    llt.cholmod().nmethods = 1;
    llt.cholmod().method[0].ordering = CHOLMOD_AMD;
    llt.analyzePattern(A_);
    if (max_flops_ > 0 && llt.cholmod().fl > max_flops_) throw SystemTooLarge(llt.cholmod().fl, llt.cholmod().lnz);
  }
  llt.factorize(A_);
  stats_.flops_per_factorization = llt.cholmod().fl;
  stats_.factor_nonzeros = llt.cholmod().lnz;
  if (llt.info() != Eigen::Success)
    throw SolverError("planarize: the guided-projection system (" + std::to_string(n_) +
                      " unknowns) could not be factorised");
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

