// The linear algebra of guided projection: the rows of a linearised least-squares problem and
// its normal equations (JᵀJ + ε²I) δ = Jᵀb, assembled straight into a fixed sparse pattern,
// reduced to the planes' unknowns by eliminating the vertices' independent 3×3 blocks, and
// solved with CHOLMOD's Cholesky (symbolic analysis once per set of unknowns, a numeric
// factorisation per step). Large systems are ordered by nested dissection, small ones by AMD. Reusing an older factor (as a chord step or as a preconditioner) was tried: the step
// penalties are small, so the factor's near-null space amplifies any change of the Jacobian
// and those iterations diverge; every step refactorises.
#pragma once
#include <Eigen/SparseCore>
#include <stdexcept>
#include <vector>

#include "core/sparse_cholesky.h"
#include "planarize/schur_complement.h"

namespace dupin::planarize_detail {

//! Rows of |J δ − b|², appended one at a time (compressed rows). The same sequence of rows and
//! columns must be produced at every step: the matrix pattern is derived once from it.
struct LeastSquaresRows {
  std::vector<int> row_begin{0}, col;
  std::vector<double> val, rhs;
  void begin_row(double b) {
    if (!rhs.empty()) row_begin.push_back(int(col.size()));
    rhs.push_back(b);
  }
  void add(int c, double value) {
    col.push_back(c);
    val.push_back(value);
  }
  void finish() {
    if (!rhs.empty()) row_begin.push_back(int(col.size()));
  }
  void clear() {
    row_begin.assign(1, 0);
    col.clear();
    val.clear();
    rhs.clear();
  }
  int rows() const { return int(rhs.size()); }
};

//! The symbolic analysis predicts a factorisation above the caller's flop budget.
struct SystemTooLarge : std::runtime_error {
  SystemTooLarge(double f, double nz)
      : std::runtime_error("planarize: normal equations too large to factorise"), flops(f), nonzeros(nz) {}
  double flops, nonzeros;
};

struct NormalEquationsStats {
  int factorizations = 0;
  double flops_per_factorization = 0;
  double factor_nonzeros = 0;
};

class NormalEquations {
 public:
  //! `max_flops` > 0: throw SystemTooLarge before the first factorisation would exceed it.
  //! The first `eliminated` unknowns, when they form 3×3 blocks that no row couples to each
  //! other (guided projection's vertices), are eliminated before the factorisation.
  NormalEquations(int unknowns, double max_flops, int eliminated = 0);
  ~NormalEquations();
  NormalEquations(const NormalEquations&) = delete;
  NormalEquations& operator=(const NormalEquations&) = delete;

  //! δ minimising |J δ − b|² + ε²|δ|² for the given rows. Throws SolverError when the matrix
  //! cannot be factorised.
  Eigen::VectorXd solve(const LeastSquaresRows& rows, double damping);
  const NormalEquationsStats& stats() const { return stats_; }

 private:
  void build_pattern(const LeastSquaresRows& rows);
  void assemble(const LeastSquaresRows& rows, double eps2);
  Eigen::VectorXd gradient(const LeastSquaresRows& rows) const;
  void factorize(Eigen::SparseMatrix<double>& M);

  int n_ = 0;
  double max_flops_ = 0;
  Eigen::SparseMatrix<double> A_;  //!< lower triangle of JᵀJ + ε²I
  // The rows' structure by column: column c's entries (indices into the rows' col/val) are
  // column_entry_[column_begin_[c] .. column_begin_[c + 1]), entry k lies in row entry_row_[k].
  std::vector<int> column_begin_, column_entry_, entry_row_;
  std::vector<int> slot_of_;  //!< assembly scratch: row → its slot in the current column

  bool has_pattern_ = false;
  int eliminated_ = 0;       //!< leading unknowns eliminated block by block (0: none)
  SchurComplement schur_;
  SparseCholesky cholesky_;
  bool has_factor_ = false;
  NormalEquationsStats stats_;
};

}  // namespace dupin::planarize_detail
