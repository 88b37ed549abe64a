// The sparse Cholesky of the solver stages (core/sparse_cholesky.h): both orders and both
// methods (simplicial, supernodal) solve the same systems, nested dissection saves flops on a
// large surface-like system, the result is the same to the bit on every call (also from
// several threads at once), and a matrix that is not positive definite is refused.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <complex>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/sparse_cholesky.h"

namespace dupin {
namespace {
using SpMat = Eigen::SparseMatrix<double>;

// Block-grid system of an n × n grid of nodes with three unknowns each (like a vertex's
// coordinates): (grid Laplacian + shift) ⊗ B with B symmetric positive definite, lower triangle.
SpMat block_grid(int n, double shift = 0.1, bool diagonal_blocks = false) {
  Eigen::Matrix3d B = (Eigen::Matrix3d() << 2, 0.5, 0.1, 0.5, 1.5, 0.2, 0.1, 0.2, 1).finished();
  if (diagonal_blocks) B = Eigen::Matrix3d(B.diagonal().asDiagonal());
  std::vector<Eigen::Triplet<double>> t;
  auto node = [n](int i, int j) { return i * n + j; };
  auto add_block = [&](int a, int b, double w) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (3 * a + r >= 3 * b + c && B(r, c) != 0) t.emplace_back(3 * a + r, 3 * b + c, w * B(r, c));
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int v = node(i, j);
      int degree = 0;
      for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= n || b >= n) continue;
        ++degree;
        if (node(a, b) > v) add_block(node(a, b), v, -1.0);
      }
      add_block(v, v, degree + shift);
    }
  SpMat A(3 * n * n, 3 * n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Eigen::VectorXd lower_times(const SpMat& lower, const Eigen::VectorXd& x) {
  return lower.selfadjointView<Eigen::Lower>() * x;
}

Eigen::VectorXd solve_with(SpMat& A, const Eigen::VectorXd& b, const CholeskyOptions& opt, double* flops = nullptr) {
  SparseCholesky cholesky;
  EXPECT_TRUE(cholesky.analyze(A, opt));
  EXPECT_TRUE(cholesky.factorize(A));
  if (flops) *flops = cholesky.flops();
  return cholesky.solve(b);
}

TEST(SparseCholesky, BothOrdersSolveTheSystem) {
  SpMat A = block_grid(40);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
  const Eigen::VectorXd x_amd = solve_with(A, b, {});
  const Eigen::VectorXd x_nd = solve_with(A, b, {.nested_dissection = true, .block = 3});
  ASSERT_EQ(x_amd.size(), b.size());
  ASSERT_EQ(x_nd.size(), b.size());
  EXPECT_LT((lower_times(A, x_amd) - b).norm(), 1e-10 * b.norm());
  EXPECT_LT((lower_times(A, x_nd) - b).norm(), 1e-10 * b.norm());
  EXPECT_LT((x_nd - x_amd).norm(), 1e-9 * x_amd.norm());
}

TEST(SparseCholesky, SeveralRightHandSidesAtOnce) {
  SpMat A = block_grid(12);
  Eigen::MatrixXd B(A.rows(), 3);
  for (int c = 0; c < 3; ++c) B.col(c) = Eigen::VectorXd::LinSpaced(A.rows(), -1.0 - c, 1.0 + 2 * c);
  SparseCholesky cholesky;
  ASSERT_TRUE(cholesky.analyze(A));
  ASSERT_TRUE(cholesky.factorize(A));
  const Eigen::MatrixXd X = cholesky.solve(B);
  ASSERT_EQ(X.cols(), 3);
  for (int c = 0; c < 3; ++c) EXPECT_LT((lower_times(A, X.col(c)) - B.col(c)).norm(), 1e-10 * B.col(c).norm());
}

TEST(SparseCholesky, NestedDissectionNeedsFewerFlopsOnALargeGrid) {
  SpMat A = block_grid(160);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
  double amd = 0, nd = 0;
  solve_with(A, b, {}, &amd);
  solve_with(A, b, {.nested_dissection = true, .block = 3}, &nd);
  EXPECT_GT(amd, 0);
  EXPECT_LT(nd, 0.9 * amd) << "nested dissection " << nd << " flops, AMD " << amd;
}

// The parametrization's line terms couple a vertex's own unknowns: its analysis then keeps
// the vertices' order and redoes only the symbolic part.
TEST(SparseCholesky, ReusedOrderSolvesAPatternChangedWithinBlocks) {
  SpMat before = block_grid(40, 0.1, true), after = block_grid(40);
  ASSERT_LT(before.nonZeros(), after.nonZeros());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(after.rows(), -1.0, 2.0);
  for (const bool nd : {false, true}) {
    SparseCholesky cholesky;
    ASSERT_TRUE(cholesky.analyze(before, {.nested_dissection = nd, .block = 3, .supernodal = true}));
    ASSERT_TRUE(cholesky.factorize(before));
    ASSERT_TRUE(cholesky.analyze(after, {.nested_dissection = nd, .block = 3, .supernodal = true, .reuse_order = true}));
    ASSERT_TRUE(cholesky.factorize(after));
    const Eigen::VectorXd x = cholesky.solve(b);
    ASSERT_EQ(x.size(), b.size());
    EXPECT_LT((lower_times(after, x) - b).norm(), 1e-10 * b.norm()) << (nd ? "nested dissection" : "AMD");
  }
}

TEST(SparseCholesky, SameBitsOnEveryCall) {
  SpMat A = block_grid(60);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), 0.5, -3.0);
  const Eigen::VectorXd first = solve_with(A, b, {.nested_dissection = true, .block = 3});
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd again = solve_with(A, b, {.nested_dissection = true, .block = 3});
    ASSERT_EQ(again.size(), first.size());
    EXPECT_EQ(0, std::memcmp(again.data(), first.data(), sizeof(double) * size_t(first.size())));
  }
}

TEST(SparseCholesky, SupernodalSolvesTheSameSystem) {
  SpMat A = block_grid(60);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
  SparseCholesky cholesky;
  ASSERT_TRUE(cholesky.analyze(A, {.nested_dissection = true, .block = 3, .supernodal = true}));
  ASSERT_TRUE(cholesky.factorize(A));
  EXPECT_TRUE(cholesky.supernodal()) << "CHOLMOD chose a simplicial factor: the test does not reach BLAS";
  const Eigen::VectorXd x = cholesky.solve(b);
  ASSERT_EQ(x.size(), b.size());
  EXPECT_LT((lower_times(A, x) - b).norm(), 1e-10 * b.norm());
  const Eigen::VectorXd simplicial = solve_with(A, b, {.nested_dissection = true, .block = 3});
  EXPECT_LT((x - simplicial).norm(), 1e-9 * simplicial.norm());
}

// The server factorises in several workers at once. A supernodal factor works through BLAS,
// whose serial OpenBLAS build shares work buffers between threads, and nested dissection
// draws from METIS's one random generator: without the lock around either, most of these
// threads got an answer that differs from the reference.
TEST(SparseCholesky, SupernodalFactorisationsInParallelGiveTheSameBits) {
  SpMat A = block_grid(70);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), 0.5, -3.0);
  const CholeskyOptions opt{.nested_dissection = true, .block = 3, .supernodal = true};
  const Eigen::VectorXd reference = solve_with(A, b, opt);
  constexpr int kThreads = 4, kRepeats = 6;
  std::vector<int> differing(kThreads, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] {
      SpMat Ak = A;
      for (int r = 0; r < kRepeats; ++r) {
        SparseCholesky cholesky;
        if (!cholesky.analyze(Ak, opt) || !cholesky.factorize(Ak)) {
          ++differing[size_t(k)];
          continue;
        }
        const Eigen::VectorXd x = cholesky.solve(b);
        if (x.size() != reference.size() ||
            std::memcmp(x.data(), reference.data(), sizeof(double) * size_t(x.size())) != 0)
          ++differing[size_t(k)];
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) EXPECT_EQ(differing[size_t(k)], 0) << "thread " << k;
}

// CHOLMOD's supernodal factorisation asks OpenMP for teams of four threads, which would stay
// in the process (and compete with the server's workers) after the first factor.
TEST(SparseCholesky, SupernodalFactorisationStartsNoThreads) {
  auto threads = [] {
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) n += entry.is_directory();
    return n;
  };
  const int before = threads();
  SpMat A = block_grid(70);
  SparseCholesky cholesky;
  ASSERT_TRUE(cholesky.analyze(A, {.nested_dissection = true, .block = 3, .supernodal = true}));
  ASSERT_TRUE(cholesky.factorize(A));
  ASSERT_TRUE(cholesky.supernodal());
  EXPECT_EQ(threads(), before);
}

TEST(SparseCholesky, LowerSolveGivesTheSchurComplementTerm) {
  SpMat A = block_grid(40);
  const int n = int(A.rows());
  std::vector<Eigen::Triplet<double>> t;  // sparse columns, like the parametrization's chains
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 4; ++k) t.emplace_back((97 * j + 31 * k + 7) % n, j, 1.0 + 0.25 * k - 0.5 * j);
  SpMat B(n, 5);
  B.setFromTriplets(t.begin(), t.end());
  for (const bool nd : {false, true})
    for (const bool supernodal : {false, true}) {
      const std::string what = std::string(nd ? "nested dissection" : "AMD") + (supernodal ? ", supernodal" : "");
      SparseCholesky cholesky;
      ASSERT_TRUE(cholesky.analyze(A, {.nested_dissection = nd, .block = 3, .supernodal = supernodal}));
      ASSERT_TRUE(cholesky.factorize(A));
      ASSERT_EQ(cholesky.supernodal(), supernodal) << what;
      const SpMat W = cholesky.lower_solve(B);
      const Eigen::MatrixXd expected = Eigen::MatrixXd(B).transpose() * cholesky.solve(Eigen::MatrixXd(B));
      const Eigen::MatrixXd got = Eigen::MatrixXd(SpMat(W.transpose() * W));
      EXPECT_LT((got - expected).norm(), 1e-10 * expected.norm()) << what;
      EXPECT_LT(W.nonZeros(), 5 * n) << "the solve filled every column: " << what;
    }
}

TEST(SparseCholesky, SolvesAHermitianSystem) {
  // A connection Laplacian on a ring of n faces (a rotation ρ across every edge) plus a shift.
  const int n = 400;
  std::vector<Eigen::Triplet<std::complex<double>>> t;
  for (int f = 0; f < n; ++f) {
    const int g = (f + 1) % n;
    const std::complex<double> rho = std::polar(1.0, 0.3 + 0.01 * f);
    if (g > f) t.emplace_back(g, f, -rho);
    else t.emplace_back(f, g, -std::conj(rho));
    t.emplace_back(f, f, 2.0 + 1e-3);
  }
  Eigen::SparseMatrix<std::complex<double>> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXcd b(n);
  for (int f = 0; f < n; ++f) b[f] = std::polar(1.0 + 0.1 * (f % 7), 0.5 * f);
  for (const bool nd : {false, true}) {
    SparseCholesky cholesky;
    ASSERT_TRUE(cholesky.analyze(A, {.nested_dissection = nd}));
    ASSERT_TRUE(cholesky.factorize(A));
    const Eigen::VectorXcd x = cholesky.solve_complex(b);
    ASSERT_EQ(x.size(), n);
    const Eigen::VectorXcd Ax = A.selfadjointView<Eigen::Lower>() * x;
    EXPECT_LT((Ax - b).norm(), 1e-9 * b.norm()) << (nd ? "nested dissection" : "AMD");
  }
}

TEST(SparseCholesky, RefusesAMatrixThatIsNotPositiveDefinite) {
  SpMat A = block_grid(10, -0.5);  // the shift makes the smallest eigenvalue negative
  SparseCholesky cholesky;
  ASSERT_TRUE(cholesky.analyze(A));
  EXPECT_FALSE(cholesky.factorize(A));
}

}  // namespace
}  // namespace dupin
