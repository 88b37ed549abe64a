// Normal equations of guided projection: fixed-pattern assembly and CHOLMOD Cholesky (see
// normal_equations.h).

#include "planarize/normal_equations.h"

#include <algorithm>
#include <string>

#include "core/errors.h"

namespace dupin::planarize_detail {
NormalEquations::NormalEquations(int unknowns, double max_flops, int eliminated)
    : n_(unknowns), max_flops_(max_flops), eliminated_(eliminated) {}
NormalEquations::~NormalEquations() = default;

// Column by column through the rows that hold it (the transpose of the row structure, kept
// for the assembly): the lower-triangle entries of JᵀJ in column c are the columns ≥ c of those
// rows, deduplicated with a marker and sorted (a column has a few dozen).
void NormalEquations::build_pattern(const LeastSquaresRows& rows) {
  const int entries = int(rows.col.size());
  entry_row_.resize(entries);
  for (int r = 0; r < rows.rows(); ++r)
    for (int k = rows.row_begin[r]; k < rows.row_begin[r + 1]; ++k) entry_row_[k] = r;
  column_begin_.assign(n_ + 1, 0);
  for (int k = 0; k < entries; ++k) ++column_begin_[rows.col[k] + 1];
  for (int c = 0; c < n_; ++c) column_begin_[c + 1] += column_begin_[c];
  column_entry_.resize(entries);
  std::vector<int> fill(column_begin_.begin(), column_begin_.end() - 1);
  for (int k = 0; k < entries; ++k) column_entry_[fill[rows.col[k]]++] = k;

  std::vector<int> mark(n_, -1), outer(n_ + 1, 0), inner;
  inner.reserve(size_t(entries) * 4);
  for (int c = 0; c < n_; ++c) {
    const size_t first = inner.size();
    mark[c] = c;
    inner.push_back(c);  // the diagonal, damped even when no row holds c
    for (int q = column_begin_[c]; q < column_begin_[c + 1]; ++q) {
      const int r = entry_row_[column_entry_[q]];
      for (int k = rows.row_begin[r]; k < rows.row_begin[r + 1]; ++k) {
        const int i = rows.col[k];
        if (i > c && mark[i] != c) mark[i] = c, inner.push_back(i);
      }
    }
    std::sort(inner.begin() + long(first), inner.end());
    outer[c + 1] = int(inner.size());
  }
  const std::vector<double> zeros(inner.size(), 0.0);
  A_ = Eigen::Map<const Eigen::SparseMatrix<double>>(n_, n_, outer[n_], outer.data(), inner.data(), zeros.data());
  A_.makeCompressed();
  slot_of_.assign(n_, 0);
}

void NormalEquations::assemble(const LeastSquaresRows& rows, double eps2) {
  double* a = A_.valuePtr();
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  for (int c = 0; c < n_; ++c) {
    for (int p = outer[c]; p < outer[c + 1]; ++p) slot_of_[inner[p]] = p, a[p] = 0.0;
    a[outer[c]] = eps2;  // the diagonal comes first in its column
    for (int q = column_begin_[c]; q < column_begin_[c + 1]; ++q) {
      const int kc = column_entry_[q], r = entry_row_[kc];
      const double vc = rows.val[kc];
      for (int k = rows.row_begin[r]; k < rows.row_begin[r + 1]; ++k)
        if (rows.col[k] >= c) a[slot_of_[rows.col[k]]] += rows.val[k] * vc;
    }
  }
}

Eigen::VectorXd NormalEquations::gradient(const LeastSquaresRows& rows) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n_);
  for (int r = 0; r < rows.rows(); ++r)
    for (int k = rows.row_begin[r]; k < rows.row_begin[r + 1]; ++k) g[rows.col[k]] += rows.val[k] * rows.rhs[r];
  return g;
}

void NormalEquations::factorize(Eigen::SparseMatrix<double>& M) {
  const int n = int(M.cols());
  if (!has_factor_) {
    // On the planes' system of a 50k-triangle mesh (19k blocks) nested dissection needs 1.18e9
    // flops against AMD's 1.82e9; below 15k blocks (and on the scattered local systems) its
    // analysis costs about what it saves. A face's three plane unknowns (a vertex's three
    // coordinates) share their pattern. Supernodal where CHOLMOD finds it pays: 2.3× faster
    // than simplicial on that system.
    CholeskyOptions order;
    order.block = 3;
    order.supernodal = true;
    order.nested_dissection = n / 3 >= 15000;
    if (!cholesky_.analyze(M, order))
      throw SolverError("planarize: the guided-projection system (" + std::to_string(n) +
                        " unknowns) could not be analysed");
    stats_.flops_per_factorization = cholesky_.flops();
    stats_.factor_nonzeros = cholesky_.nonzeros();
    if (max_flops_ > 0 && cholesky_.flops() > max_flops_) throw SystemTooLarge(cholesky_.flops(), cholesky_.nonzeros());
  }
  if (!cholesky_.factorize(M))
    throw SolverError("planarize: the guided-projection system (" + std::to_string(n) +
                      " unknowns) could not be factorised");
  has_factor_ = true;
  ++stats_.factorizations;
}

Eigen::VectorXd NormalEquations::solve(const LeastSquaresRows& rows, double damping) {
  if (!has_pattern_) {
    if (eliminated_ > 0 && !schur_.build_pattern(rows, n_, eliminated_)) eliminated_ = 0;
    if (eliminated_ == 0) build_pattern(rows);
    has_pattern_ = true;
  }
  const Eigen::VectorXd b = gradient(rows);
  Eigen::VectorXd delta;
  if (eliminated_ > 0) {
    if (!schur_.assemble(rows, damping * damping))
      throw SolverError("planarize: the guided-projection system (" + std::to_string(n_) +
                        " unknowns) could not be factorised");
    factorize(schur_.matrix());
    const Eigen::VectorXd reduced = cholesky_.solve(schur_.reduce(b));
    if (reduced.size() == n_ - eliminated_) delta = schur_.expand(b, reduced);
  } else {
    assemble(rows, damping * damping);
    factorize(A_);
    delta = cholesky_.solve(b);
  }
  if (delta.size() != n_) throw SolverError("planarize: the guided-projection solve failed");
  return delta;
}

}  // namespace dupin::planarize_detail

