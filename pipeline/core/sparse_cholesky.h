// Sparse Cholesky factorisation A = LLᵀ of the solver stages' symmetric positive definite
// systems, with CHOLMOD's simplicial method, or its supernodal one on request. Large blocks of
// memory go on transparent huge pages: touching a 100 MB factor for the first time on 4 KiB pages
// cost 0.15–0.2 s per new factor (a page fault per page).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>

namespace dupin {

struct CholeskyOptions {
  //! Order by nested dissection (CHOLMOD's: METIS bisection, CAMD inside the parts) on the graph
  //! of the unknowns' blocks instead of AMD: fewer flops on large systems (40 % on a
  //! 50k-triangle mesh's guided projection), for an analysis ten times as long.
  bool nested_dissection = false;
  //! Unknowns come in blocks of this many consecutive columns that couple alike (3 for a
  //! vertex's coordinates); the dissection works on the blocks' graph.
  int block = 1;
  //! Let CHOLMOD choose a supernodal factorisation (dense kernels through BLAS) where its
  //! supernodes are large enough (flops per factor entry ≥ 40), else simplicial. BLAS is
  //! entered by one thread at a time (see the .cpp).
  bool supernodal = false;
  //! Analyse with the fill-reducing order of this factor's previous analysis (same size), for a
  //! pattern that changed only within the blocks the order was made for: the symbolic analysis
  //! is redone, the ordering (most of the analysis's time) is not.
  bool reuse_order = false;
};

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  //! Symbolic analysis of the lower triangle of `A` (compressed columns, sorted); false on
  //! failure. A complex A is Hermitian (its upper triangle the conjugate of the lower).
  bool analyze(Eigen::SparseMatrix<double>& A, const CholeskyOptions& opt = {});
  bool analyze(Eigen::SparseMatrix<std::complex<double>>& A, const CholeskyOptions& opt = {});
  //! Numeric factorisation of `A` (the analysed pattern); false when A is not positive definite.
  bool factorize(Eigen::SparseMatrix<double>& A);
  bool factorize(Eigen::SparseMatrix<std::complex<double>>& A);
  //! x = A⁻¹ b for every column of b (of the matrix last factorised, real or complex as b); an
  //! empty result on failure.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  Eigen::VectorXcd solve_complex(const Eigen::VectorXcd& b) const;
  //! W = L⁻¹ P B for the factor P A Pᵀ = L Lᵀ and a sparse B (#A by k), so that
  //! Bᵀ A⁻¹ B = Wᵀ W. Column by column, each visiting only the columns of L its non-zeros reach
  //! (their elimination-tree paths): far cheaper than dense solves when B's columns are sparse.
  Eigen::SparseMatrix<double> lower_solve(const Eigen::SparseMatrix<double>& B) const;

  double flops() const;      //!< of one factorisation, from the analysis
  double nonzeros() const;   //!< of the factor, from the analysis
  bool analyzed() const;
  bool supernodal() const;   //!< whether the analysis chose a supernodal factor

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dupin
