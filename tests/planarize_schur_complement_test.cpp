// Elimination of guided projection's vertex blocks (planarize/schur_complement.h): the reduced
// system's solution, expanded, solves the full one; blocks that couple to each other are not
// eliminated.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "planarize/schur_complement.h"

namespace dupin::planarize_detail {
namespace {
using SpMat = Eigen::SparseMatrix<double>;

// JᵀJ + εI for rows like guided projection's: each row holds one "vertex" block (3 columns of
// the first 3·nv) and one "face" block (3 of the last 3·nf), with the given vertex–face pairs;
// `vertex_pair` adds rows that hold two vertex blocks (which the elimination must refuse).
SpMat normal_matrix(int nv, int nf, const std::vector<std::pair<int, int>>& incidences,
                    const std::vector<std::pair<int, int>>& vertex_pair = {}) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 3 * (nv + nf);
  std::vector<Eigen::Triplet<double>> rows;
  int r = 0;
  auto add_row = [&](int block_a, int block_b) {
    for (int k = 0; k < 3; ++k) rows.emplace_back(r, 3 * block_a + k, u(rng));
    for (int k = 0; k < 3; ++k) rows.emplace_back(r, 3 * block_b + k, u(rng));
    ++r;
  };
  for (auto [v, f] : incidences) add_row(v, nv + f), add_row(v, nv + f);
  for (auto [a, b] : vertex_pair) add_row(a, b);
  SpMat J(r, n);
  J.setFromTriplets(rows.begin(), rows.end());
  SpMat I(n, n);
  I.setIdentity();
  SpMat A = SpMat(J.transpose() * J) + 1e-3 * I;
  SpMat lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  return lower;
}

std::vector<std::pair<int, int>> hexagon_strip_incidences(int nv, int nf) {
  std::vector<std::pair<int, int>> out;  // every face holds six vertices, neighbours share two
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 6; ++k) out.emplace_back((4 * f + k) % nv, f);
  return out;
}

TEST(SchurComplement, ReducedSolutionSolvesTheFullSystem) {
  const int nv = 80, nf = 20;
  SpMat A = normal_matrix(nv, nf, hexagon_strip_incidences(nv, nf));
  SchurComplement schur;
  ASSERT_TRUE(schur.build_pattern(A, 3 * nv));
  ASSERT_TRUE(schur.assemble(A));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -2.0, 1.0);
  const Eigen::MatrixXd S = Eigen::MatrixXd(schur.matrix()).selfadjointView<Eigen::Lower>();
  ASSERT_EQ(S.rows(), 3 * nf);
  const Eigen::VectorXd reduced = S.ldlt().solve(schur.reduce(b));
  const Eigen::VectorXd x = schur.expand(b, reduced);
  const Eigen::MatrixXd full = Eigen::MatrixXd(A).selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd expected = full.ldlt().solve(b);
  EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((full * x - b).norm(), 1e-9 * b.norm());

  // The complement's values follow a new matrix of the same pattern.
  SpMat A2 = A;
  for (int k = 0; k < A2.nonZeros(); ++k) A2.valuePtr()[k] *= 1.0 + 0.01 * (k % 5);
  for (int c = 0; c < A2.cols(); ++c) A2.coeffRef(c, c) += 1.0;
  ASSERT_TRUE(schur.assemble(A2));
  const Eigen::MatrixXd S2 = Eigen::MatrixXd(schur.matrix()).selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd x2 = schur.expand(b, S2.ldlt().solve(schur.reduce(b)));
  const Eigen::MatrixXd full2 = Eigen::MatrixXd(A2).selfadjointView<Eigen::Lower>();
  EXPECT_LT((full2 * x2 - b).norm(), 1e-9 * b.norm());
}

TEST(SchurComplement, ComplementHasTheDualGraphOfTheFaces) {
  const int nv = 80, nf = 20;
  SpMat A = normal_matrix(nv, nf, hexagon_strip_incidences(nv, nf));
  SchurComplement schur;
  ASSERT_TRUE(schur.build_pattern(A, 3 * nv));
  ASSERT_TRUE(schur.assemble(A));
  // Face f shares vertices with f ± 1 only (four apart, six wide): a block tridiagonal band,
  // closed into a ring by the last faces wrapping round; lower triangle of 3×3 blocks.
  const SpMat& S = schur.matrix();
  for (int c = 0; c < S.outerSize(); ++c)
    for (SpMat::InnerIterator it(S, c); it; ++it) {
      const int fi = int(it.row()) / 3, fj = int(it.col()) / 3;
      const int gap = std::min(std::abs(fi - fj), nf - std::abs(fi - fj));
      EXPECT_LE(gap, 1) << "faces " << fi << " and " << fj << " share no vertex";
      EXPECT_GE(it.row(), it.col());
    }
}

TEST(SchurComplement, RefusesBlocksThatCoupleToEachOther) {
  const int nv = 30, nf = 6;
  SpMat A = normal_matrix(nv, nf, hexagon_strip_incidences(nv, nf), {{2, 7}});
  SchurComplement schur;
  EXPECT_FALSE(schur.build_pattern(A, 3 * nv));
  EXPECT_FALSE(schur.build_pattern(A, 3 * nv - 1));  // not whole blocks
}

}  // namespace
}  // namespace dupin::planarize_detail
