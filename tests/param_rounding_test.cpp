// Integer side of the seamless parametrization: exact constraint elimination (unit pivots and
// the Euclid fallback) and greedy rounding.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "param/rounding.h"

using namespace dupin::param_detail;

namespace {
// Value of unknown u for free variables y.
long long value(const IntegerSpace& Z, int u, const std::vector<long long>& y) {
  long long s = 0;
  for (const auto& [j, c] : Z.expression(u)) s += c * y[j];
  return s;
}
}  // namespace

TEST(IntegerSpace, UnitAndEuclidPivotsKeepTheIntegerLattice) {
  // x0..x4 with 2x0 + 4x1 − 6x2 = 0 (no unit coefficient), x3 − x4 + x0 = 0, 3x1 + 5x4 = 0.
  IntegerSpace Z(5);
  Z.add_constraint({{0, 2}, {1, 4}, {2, -6}});
  Z.add_constraint({{0, 1}, {3, 1}, {4, -1}});
  Z.add_constraint({{1, 3}, {4, 5}});
  Z.finalize();
  ASSERT_EQ(Z.num_free(), 2);  // 5 unknowns, 3 independent constraints
  // Every integer choice of the free variables satisfies the constraints exactly...
  for (long long a = -3; a <= 3; ++a)
    for (long long b = -3; b <= 3; ++b) {
      const std::vector<long long> y = {a, b};
      long long x[5];
      for (int u = 0; u < 5; ++u) x[u] = value(Z, u, y);
      EXPECT_EQ(2 * x[0] + 4 * x[1] - 6 * x[2], 0);
      EXPECT_EQ(x[0] + x[3] - x[4], 0);
      EXPECT_EQ(3 * x[1] + 5 * x[4], 0);
    }
  // ...and every integer solution is reached: x = (1, −5, −3, 2, 3) is one (2 − 20 + 18 = 0,
  // 1 + 2 − 3 = 0, −15 + 15 = 0). Find y by brute force.
  bool found = false;
  for (long long a = -20; a <= 20 && !found; ++a)
    for (long long b = -20; b <= 20 && !found; ++b) {
      const std::vector<long long> y = {a, b};
      found = value(Z, 0, y) == 1 && value(Z, 1, y) == -5 && value(Z, 2, y) == -3 &&
              value(Z, 3, y) == 2 && value(Z, 4, y) == 3;
    }
  EXPECT_TRUE(found);
}

TEST(IntegerSpace, RedundantAndFixingRows) {
  IntegerSpace Z(3);
  Z.add_constraint({{0, 1}, {1, -1}});
  Z.add_constraint({{0, 2}, {1, -2}});  // redundant
  Z.add_constraint({{2, 3}});           // 3·x2 = 0 → x2 = 0
  Z.finalize();
  EXPECT_EQ(Z.num_free(), 1);
  EXPECT_TRUE(Z.expression(2).empty());
  const std::vector<long long> y = {7};
  EXPECT_EQ(value(Z, 0, y), value(Z, 1, y));
}

TEST(GreedyRound, DiagonalSystemRoundsEachVariable) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(3, 3) * 2;
  Eigen::VectorXd r(3);
  r << 2.4, -5.2, 0.9;  // y* = (1.2, −2.6, 0.45)
  int steps = 0;
  auto y = greedy_round(S, r, -1, &steps);
  EXPECT_EQ(steps, 3);
  EXPECT_EQ(y, (std::vector<long long>{1, -3, 0}));
}

TEST(GreedyRound, CoupledSystemUpdatesTheOthers) {
  // Strong coupling: fixing y0 = 0 (closest to an integer: 0.1) drags y1 along.
  Eigen::MatrixXd S(2, 2);
  S << 1, 0.9, 0.9, 1;
  const Eigen::VectorXd ystar = Eigen::Vector2d(0.1, 0.45);
  const Eigen::VectorXd r = S * ystar;
  int steps = 0;
  auto y = greedy_round(S, r, -1, &steps);
  // After y0 = 0: y1 = r1 / S11 = (0.9·0.1 + 0.45) = 0.54 → 1.
  EXPECT_EQ(y, (std::vector<long long>{0, 1}));
  // With no single steps everything is rounded at once: (0, 0).
  auto z = greedy_round(S, r, 0, &steps);
  EXPECT_EQ(steps, 0);
  EXPECT_EQ(z, (std::vector<long long>{0, 0}));
}

TEST(GreedyRound, FirstFlipTakesTheOtherSideOfTheMostAmbiguousUnknown) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(3, 3) * 2;
  Eigen::VectorXd r(3);
  r << 2.4, -5.2, 0.9;  // y* = (1.2, −2.6, 0.45): by nearness to a half-integer 2, 1, 0
  int steps = 0;
  // The nearest (y2 = 0.45, plainly 0) goes to 1; the others round as before.
  EXPECT_EQ(greedy_round(S, r, -1, &steps, {}, 0), (std::vector<long long>{1, -3, 1}));
  EXPECT_EQ(steps, 3);
  // The second (y1 = −2.6, plainly −3) goes to −2; the index wraps around the unknowns.
  EXPECT_EQ(greedy_round(S, r, -1, &steps, {}, 1), (std::vector<long long>{1, -2, 0}));
  EXPECT_EQ(greedy_round(S, r, -1, &steps, {}, 4), (std::vector<long long>{1, -2, 0}));
  EXPECT_EQ(greedy_round(S, r, -1, &steps, {}, 2), (std::vector<long long>{2, -3, 0}));
}
