// Elimination of independent 3×3 blocks from a sparse symmetric positive definite system.
//
// In guided projection's normal equations no row holds two vertices: a vertex's three
// coordinates couple only to themselves and to the planes of its faces. So the vertex blocks
// can be eliminated exactly, one 3×3 Cholesky each, leaving the Schur complement over the
// planes alone: a third of the unknowns, coupled face to face wherever two faces share a
// vertex (the dual mesh's graph). Its factor needs a fraction of the full system's flops
// (a face row separates the mesh with fewer unknowns than a vertex path does).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace dupin::planarize_detail {

class SchurComplement {
 public:
  //! The pattern of the complement of A's first `eliminated` columns (3×3 blocks) in A, the
  //! lower triangle of a symmetric matrix (compressed columns, sorted). False when those
  //! blocks couple to each other, or `eliminated` is not a multiple of 3: then nothing can be
  //! eliminated this way.
  bool build_pattern(const Eigen::SparseMatrix<double>& A, int eliminated);

  //! The complement's values from A's (same pattern as at build_pattern); false when an
  //! eliminated block is not positive definite.
  bool assemble(const Eigen::SparseMatrix<double>& A);

  //! The lower triangle of S = A_rr − A_re A_ee⁻¹ A_er (compressed columns, sorted).
  Eigen::SparseMatrix<double>& matrix() { return S_; }

  //! The right-hand side of the reduced system for the full one's b: b_r − A_re A_ee⁻¹ b_e.
  Eigen::VectorXd reduce(const Eigen::VectorXd& b) const;

  //! The full solution from the reduced one's x_r: x_e = A_ee⁻¹ (b_e − A_er x_r).
  Eigen::VectorXd expand(const Eigen::VectorXd& b, const Eigen::VectorXd& x_reduced) const;

 private:
  // One coupling of an eliminated block e to a kept block: its 3×3 entries A(r, e) sit in
  // A's columns 3e..3e+2 at `slot` + k·(column offset); see the .cpp.
  struct Coupling {
    int kept_block;       //!< index of the kept block (0-based in the reduced system)
    int slot[3];          //!< A's value index of the block's first row, per column of e
  };
  int eliminated_ = 0, kept_ = 0;  // columns
  std::vector<int> coupling_begin_;  // per eliminated block, into couplings_
  std::vector<Coupling> couplings_;
  std::vector<int> diagonal_slot_;   // per eliminated block and column: A's value index of its diagonal
  // Per eliminated block: the value index in S of each pair (i ≥ j) of its couplings' blocks,
  // per column of block j: pair_slot_[pair_begin_[e] + 3·p + k].
  std::vector<int> pair_begin_, pair_slot_;
  std::vector<int> kept_slot_;       // per value of A in the kept columns: its value index in S
  std::vector<Eigen::Matrix3d> factor_;  // per eliminated block: L of its 3×3 Cholesky
  std::vector<Eigen::Matrix3d> scaled_;  // per coupling: L⁻¹ A_er (3×3)
  Eigen::SparseMatrix<double> S_;
};

}  // namespace dupin::planarize_detail
