// Elimination of independent 3×3 blocks from the normal equations of a least-squares problem.
//
// In guided projection's rows no row holds two vertices: a vertex's three coordinates couple
// only to themselves and to the planes of its faces. So the vertex blocks of JᵀJ can be
// eliminated exactly, one 3×3 Cholesky each, leaving the Schur complement over the planes
// alone: a third of the unknowns, coupled face to face wherever two faces share a vertex (the
// dual mesh's graph). It is assembled straight from the rows (JᵀJ itself is never formed), and
// its factor has dense blocks that a supernodal factorisation uses.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "planarize/least_squares_rows.h"

namespace dupin::planarize_detail {

class SchurComplement {
 public:
  //! The pattern of the complement, in JᵀJ + ε²I for `rows` over `unknowns` columns, of its
  //! first `eliminated` columns (3×3 blocks). False when a row holds two of those blocks, or
  //! the columns do not come in whole blocks: then nothing can be eliminated this way.
  bool build_pattern(const LeastSquaresRows& rows, int unknowns, int eliminated);

  //! The complement's values for rows of the same structure as at build_pattern (new values);
  //! false when an eliminated block is not positive definite.
  bool assemble(const LeastSquaresRows& rows, double eps2);

  //! The lower triangle of S = A_rr − A_re A_ee⁻¹ A_er (compressed columns, sorted).
  Eigen::SparseMatrix<double>& matrix() { return S_; }

  //! The right-hand side of the reduced system for the full one's b: b_r − A_re A_ee⁻¹ b_e.
  Eigen::VectorXd reduce(const Eigen::VectorXd& b) const;

  //! The full solution from the reduced one's x_r: x_e = A_ee⁻¹ (b_e − A_er x_r).
  Eigen::VectorXd expand(const Eigen::VectorXd& b, const Eigen::VectorXd& x_reduced) const;

 private:
  int eliminated_ = 0, kept_ = 0;       // columns
  std::vector<int> row_block_;          // per row: its eliminated block, or -1
  // Couplings of the eliminated blocks to kept blocks, by eliminated block:
  // coupling_block_[coupling_begin_[e] .. coupling_begin_[e + 1]) (kept block indices).
  std::vector<int> coupling_begin_, coupling_block_;
  std::vector<int> entry_coupling_;     // per entry of the rows in a kept column: its coupling, or -1
  // Per row, the value index in S of each product of two of its kept entries (column of the
  // first ≥ the second's), in the order of a double loop over the row's entries.
  std::vector<int> row_pair_slot_;
  // Per eliminated block, the value index in S of each pair (i ≥ j) of its couplings' blocks,
  // per column of block j: pair_slot_[pair_begin_[e] + 3·p + k].
  std::vector<int> pair_begin_, pair_slot_;
  std::vector<Eigen::Matrix3d> diagonal_;  // per eliminated block: A_ee, then its Cholesky factor L
  std::vector<Eigen::Matrix3d> coupling_;  // per coupling: A_er (3×3), then L⁻¹ A_er
  Eigen::SparseMatrix<double> S_;
};

}  // namespace dupin::planarize_detail
