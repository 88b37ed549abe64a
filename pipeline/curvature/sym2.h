// Closed-form helpers for symmetric 2×2 matrices (eigen-decomposition, functions of SPD
// tensors) shared by the curvature and metric stages; internal to pipeline/curvature.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace dupin::sym2 {

//! Eigen-decomposition of the symmetric [[a, b], [b, c]]: l0 ≤ l1, unit u0 ⟂ u1 with u1 = J u0
//! (counter-clockwise quarter turn), so (u0, u1) is a right-handed basis.
struct Eig {
  double l0, l1;
  Eigen::Vector2d u0, u1;
};

inline Eig eig(const Eigen::Matrix2d& M) {
  const double a = M(0, 0), b = 0.5 * (M(0, 1) + M(1, 0)), c = M(1, 1);
  const double mean = 0.5 * (a + c), half = 0.5 * (a - c);
  const double r = std::hypot(half, b);
  Eig e;
  e.l0 = mean - r;
  e.l1 = mean + r;
  // Angle of the eigenvector of l1 is ½·atan2(2b, a − c); stable also for nearly isotropic M.
  const double phi = 0.5 * std::atan2(b, half);
  e.u1 = Eigen::Vector2d(std::cos(phi), std::sin(phi));
  e.u0 = Eigen::Vector2d(e.u1.y(), -e.u1.x());  // u1 = J u0
  return e;
}

//! U diag(g(l0), g(l1)) Uᵀ for a function g of the eigenvalues.
template <class G>
Eigen::Matrix2d apply(const Eig& e, G g) {
  return g(e.l0) * e.u0 * e.u0.transpose() + g(e.l1) * e.u1 * e.u1.transpose();
}

}  // namespace dupin::sym2
