// Elimination of guided projection's vertex blocks (planarize/schur_complement.h): the reduced
// system's solution, expanded, solves the full normal equations; the complement couples the
// faces that share a vertex; rows that hold two vertex blocks are not eliminated, and the
// normal equations (planarize/normal_equations.h) then solve the whole system instead.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "planarize/normal_equations.h"
#include "planarize/schur_complement.h"

namespace dupin::planarize_detail {
namespace {

// Rows like guided projection's, over the columns of nv "vertex" blocks then nf "face" blocks:
// two flatness-like rows per vertex–face incidence (three vertex and three face columns each),
// one regulariser row per vertex coordinate, and `vertex_pair` rows that hold two vertex blocks
// (which the elimination must refuse).
LeastSquaresRows make_rows(int nv, const std::vector<std::pair<int, int>>& incidences,
                           const std::vector<std::pair<int, int>>& vertex_pair = {}, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LeastSquaresRows rows;
  auto add_row = [&](int block_a, int block_b) {
    rows.begin_row(u(rng));
    for (int k = 0; k < 3; ++k) rows.add(3 * block_a + k, u(rng));
    for (int k = 0; k < 3; ++k) rows.add(3 * block_b + k, u(rng));
  };
  for (auto [v, f] : incidences) add_row(v, nv + f), add_row(v, nv + f);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) rows.begin_row(0.0), rows.add(3 * v + k, 0.1);
  for (auto [a, b] : vertex_pair) add_row(a, b);
  rows.finish();
  return rows;
}

// JᵀJ + ε²I and Jᵀb, dense.
void dense_normal_equations(const LeastSquaresRows& rows, int n, double eps2, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  A = eps2 * Eigen::MatrixXd::Identity(n, n);
  b = Eigen::VectorXd::Zero(n);
  for (int r = 0; r < rows.rows(); ++r)
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p) {
      b[rows.col[p]] += rows.val[p] * rows.rhs[r];
      for (int q = rows.row_begin[r]; q < rows.row_begin[r + 1]; ++q) A(rows.col[p], rows.col[q]) += rows.val[p] * rows.val[q];
    }
}

std::vector<std::pair<int, int>> hexagon_strip_incidences(int nv, int nf) {
  std::vector<std::pair<int, int>> out;  // every face holds six vertices, neighbours share two
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 6; ++k) out.emplace_back((4 * f + k) % nv, f);
  return out;
}

Eigen::VectorXd solve_reduced(SchurComplement& schur, const Eigen::VectorXd& b) {
  const Eigen::MatrixXd S = Eigen::MatrixXd(schur.matrix()).selfadjointView<Eigen::Lower>();
  return schur.expand(b, S.ldlt().solve(schur.reduce(b)));
}

TEST(SchurComplement, ReducedSolutionSolvesTheFullSystem) {
  const int nv = 80, nf = 20, n = 3 * (nv + nf);
  const double eps2 = 1e-3;
  LeastSquaresRows rows = make_rows(nv, hexagon_strip_incidences(nv, nf));
  SchurComplement schur;
  ASSERT_TRUE(schur.build_pattern(rows, n, 3 * nv));
  ASSERT_TRUE(schur.assemble(rows, eps2));
  ASSERT_EQ(schur.matrix().rows(), 3 * nf);
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  dense_normal_equations(rows, n, eps2, A, b);
  const Eigen::VectorXd x = solve_reduced(schur, b);
  const Eigen::VectorXd expected = A.ldlt().solve(b);
  EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((A * x - b).norm(), 1e-9 * b.norm());

  // New values in the same rows (the next step): the complement follows them.
  const LeastSquaresRows next = make_rows(nv, hexagon_strip_incidences(nv, nf), {}, 11);
  ASSERT_TRUE(schur.assemble(next, eps2));
  dense_normal_equations(next, n, eps2, A, b);
  EXPECT_LT((A * solve_reduced(schur, b) - b).norm(), 1e-9 * b.norm());
}

TEST(SchurComplement, ComplementHasTheDualGraphOfTheFaces) {
  const int nv = 80, nf = 20;
  LeastSquaresRows rows = make_rows(nv, hexagon_strip_incidences(nv, nf));
  SchurComplement schur;
  ASSERT_TRUE(schur.build_pattern(rows, 3 * (nv + nf), 3 * nv));
  ASSERT_TRUE(schur.assemble(rows, 1e-3));
  // Face f shares vertices with f ± 1 only (four apart, six wide), closed into a ring by the last
  // faces wrapping round: a lower triangle of 3×3 blocks on a cyclic band.
  const Eigen::SparseMatrix<double>& S = schur.matrix();
  int off_diagonal_blocks = 0;
  for (int c = 0; c < S.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(S, c); it; ++it) {
      const int fi = int(it.row()) / 3, fj = int(it.col()) / 3;
      const int gap = std::min(std::abs(fi - fj), nf - std::abs(fi - fj));
      EXPECT_LE(gap, 1) << "faces " << fi << " and " << fj << " share no vertex";
      EXPECT_GE(it.row(), it.col());
      off_diagonal_blocks += fi != fj;
    }
  EXPECT_EQ(off_diagonal_blocks, 9 * nf);  // nf neighbour pairs, 9 entries each
}

TEST(SchurComplement, RefusesRowsThatHoldTwoVertices) {
  const int nv = 30, nf = 6, n = 3 * (nv + nf);
  SchurComplement schur;
  EXPECT_FALSE(schur.build_pattern(make_rows(nv, hexagon_strip_incidences(nv, nf), {{2, 7}}), n, 3 * nv));
  EXPECT_FALSE(schur.build_pattern(make_rows(nv, hexagon_strip_incidences(nv, nf)), n, 3 * nv - 1));  // not whole blocks
  EXPECT_TRUE(schur.build_pattern(make_rows(nv, hexagon_strip_incidences(nv, nf)), n, 3 * nv));
}

TEST(NormalEquations, SameStepWithAndWithoutElimination) {
  const int nv = 80, nf = 20, n = 3 * (nv + nf);
  const double damping = 0.03;
  for (const bool coupled : {false, true}) {  // coupled: a row holds two vertices
    const std::vector<std::pair<int, int>> pairs = coupled ? std::vector<std::pair<int, int>>{{3, 50}} : std::vector<std::pair<int, int>>{};
    const LeastSquaresRows rows = make_rows(nv, hexagon_strip_incidences(nv, nf), pairs);
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    dense_normal_equations(rows, n, damping * damping, A, b);
    const Eigen::VectorXd expected = A.ldlt().solve(b);
    NormalEquations eliminating(n, 0, 3 * nv), whole(n, 0);
    const Eigen::VectorXd x1 = eliminating.solve(rows, damping), x2 = whole.solve(rows, damping);
    EXPECT_LT((x1 - expected).norm(), 1e-9 * expected.norm()) << (coupled ? "coupled" : "eliminated");
    EXPECT_LT((x2 - expected).norm(), 1e-9 * expected.norm()) << (coupled ? "coupled" : "eliminated");
    // The factorised system is the planes' alone when the vertices could be eliminated.
    EXPECT_EQ(eliminating.stats().factor_nonzeros < whole.stats().factor_nonzeros, !coupled);
  }
}

}  // namespace
}  // namespace dupin::planarize_detail
