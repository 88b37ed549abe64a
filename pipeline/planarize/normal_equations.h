// The linear algebra of guided projection: the normal equations (JᵀJ + ε²I) δ = Jᵀb of a
// linearised least-squares problem, reduced to the planes' unknowns by eliminating the
// vertices' independent 3×3 blocks (or, should a row hold two vertices, assembled whole into a
// fixed sparse pattern), and solved with CHOLMOD's Cholesky (symbolic analysis once per set of
// unknowns, a numeric factorisation per step). Large systems are ordered by nested dissection,
// small ones by AMD. Reusing an older factor (as a chord step or as a preconditioner) was
// tried: the step penalties are small, so the factor's near-null space amplifies any change of
// the Jacobian and those iterations diverge; every step refactorises.
#pragma once
#include <Eigen/SparseCore>
#include <stdexcept>
#include <vector>

#include "core/sparse_cholesky.h"
#include "planarize/least_squares_rows.h"
#include "planarize/schur_complement.h"

namespace dupin::planarize_detail {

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
