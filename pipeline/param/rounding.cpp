// Integer constraint elimination and greedy rounding for the seamless parametrization
// (Bommes et al. 2009 MIQ §4; docs/method.md "Seamless parametrization").
#include "param/rounding.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "core/errors.h"

namespace dupin::param_detail {

namespace {
constexpr long long kCoefLimit = 1LL << 40;

void add_scaled(IntRow& dst, const IntRow& src, long long s) {
  if (s == 0 || src.empty()) return;
  IntRow out;
  out.reserve(dst.size() + src.size());
  size_t i = 0, j = 0;
  while (i < dst.size() || j < src.size()) {
    if (j == src.size() || (i < dst.size() && dst[i].first < src[j].first)) {
      out.push_back(dst[i++]);
    } else if (i == dst.size() || src[j].first < dst[i].first) {
      out.emplace_back(src[j].first, s * src[j].second);
      ++j;
    } else {
      const long long c = dst[i].second + s * src[j].second;
      if (c != 0) out.emplace_back(dst[i].first, c);
      ++i, ++j;
    }
  }
  for (const auto& e : out)
    if (std::llabs(e.second) > kCoefLimit)
      throw SolverError("param: integer constraint elimination overflowed (coefficient " +
                        std::to_string(e.second) + ")");
  dst.swap(out);
}

long long coef_of(const IntRow& r, int y) {
  auto it = std::lower_bound(r.begin(), r.end(), std::make_pair(y, LLONG_MIN));
  return (it != r.end() && it->first == y) ? it->second : 0;
}
}  // namespace

IntegerSpace::IntegerSpace(int n) : expr_(n), alive_(n, 1), num_free_(n) {
  for (int u = 0; u < n; ++u) expr_[u] = {{u, 1}};
}

void IntegerSpace::substitute(int y, const IntRow& repl) {
  for (auto& e : expr_) {
    const long long c = coef_of(e, y);
    if (c == 0) continue;
    add_scaled(e, {{y, 1}}, -c);  // remove y
    add_scaled(e, repl, c);
  }
  alive_[y] = 0;
}

void IntegerSpace::add_constraint(const IntRow& row, const std::vector<int>& preferred) {
  IntRow r;
  for (const auto& [u, c] : row) add_scaled(r, expr_[u], c);
  while (!r.empty()) {
    int pivot = -1;
    for (int u : preferred) {  // a preferred unknown that is still its own free variable
      if (expr_[u].size() == 1 && expr_[u][0].second == 1 && alive_[expr_[u][0].first]) {
        const long long c = coef_of(r, expr_[u][0].first);
        if (c == 1 || c == -1) {
          pivot = expr_[u][0].first;
          break;
        }
      }
    }
    if (pivot < 0)
      for (const auto& [y, c] : r)
        if (c == 1 || c == -1) {
          pivot = y;
          break;
        }
    if (pivot >= 0) {
      const long long cp = coef_of(r, pivot);  // ±1, so 1/cp = cp
      IntRow repl;
      for (const auto& [y, c] : r)
        if (y != pivot) repl.emplace_back(y, -cp * c);
      substitute(pivot, repl);
      return;
    }
    if (r.size() == 1) {  // g·y = 0 with |g| ≥ 2: y = 0
      substitute(r[0].first, {});
      return;
    }
    // Euclid step: with a the smallest |c|, y_a := y_a − q·y_b reduces c_b to c_b mod c_a.
    size_t ia = 0;
    for (size_t i = 1; i < r.size(); ++i)
      if (std::llabs(r[i].second) < std::llabs(r[ia].second)) ia = i;
    const int ya = r[ia].first;
    const long long ca = r[ia].second;
    for (size_t i = 0; i < r.size(); ++i) {
      if (i == ia) continue;
      const long long q = r[i].second / ca;
      if (q == 0) continue;
      const int yb = r[i].first;
      for (auto& e : expr_) {
        const long long c = coef_of(e, ya);
        if (c != 0) add_scaled(e, {{yb, 1}}, -q * c);
      }
    }
    IntRow nr;
    for (const auto& [y, c] : r) {
      if (y == ya) {
        nr.emplace_back(y, c);
        continue;
      }
      const long long c2 = c - (c / ca) * ca;
      if (c2 != 0) nr.emplace_back(y, c2);
    }
    r.swap(nr);
  }
}

void IntegerSpace::finalize() {
  std::vector<int> id(alive_.size(), -1);
  num_free_ = 0;
  for (size_t y = 0; y < alive_.size(); ++y)
    if (alive_[y]) id[y] = num_free_++;
  for (auto& e : expr_) {
    for (auto& [y, c] : e) y = id[y];
    std::sort(e.begin(), e.end());
  }
}

namespace {

// Greedy rounding's state: S⁻¹ over the unknowns (C), their optimum given the fixed ones (y).
struct GreedyState {
  Eigen::MatrixXd C;
  Eigen::VectorXd y;
  std::vector<uint8_t> fixed;
  int taken = 0;

  // y_i := v and the others their exact optimum given it (rank-one update of S⁻¹).
  void fix(int i, double v, const std::function<void(double)>& done_fraction) {
    const double cii = C(i, i);
    if (cii > 1e-300) {
      const Eigen::VectorXd col = C.col(i);
      y += col * ((v - y[i]) / cii);
      C.noalias() -= col * (col.transpose() / cii);
    }
    y[i] = v;
    fixed[i] = 1;
    ++taken;
    if (done_fraction) done_fraction(double(taken) / double(y.size()));
  }

  // Fixes the unknown nearest an integer, one at a time, up to max_steps in all (−1: no cap);
  // returns every value rounded.
  std::vector<long long> round_rest(int max_steps, const std::function<void(double)>& done_fraction) {
    const int n = static_cast<int>(y.size());
    while (taken < n && !(max_steps >= 0 && taken >= max_steps)) {
      int best = -1;
      double best_d = 2;
      for (int i = 0; i < n; ++i) {
        if (fixed[i]) continue;
        const double d = std::abs(y[i] - std::round(y[i]));
        if (d < best_d) best_d = d, best = i;
      }
      fix(best, std::round(y[best]), done_fraction);
    }
    std::vector<long long> out(n);
    for (int i = 0; i < n; ++i) out[i] = static_cast<long long>(std::llround(y[i]));
    return out;
  }
};

}  // namespace

std::vector<long long> greedy_round(const Eigen::MatrixXd& S, const Eigen::VectorXd& r,
                                    int max_steps, int* steps,
                                    const std::function<void(double)>& done_fraction, int first_flip) {
  const int n = static_cast<int>(r.size());
  if (steps) *steps = 0;
  if (n == 0) return {};
  Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
    throw SolverError("param: the reduced integer system is singular (" + std::to_string(n) +
                      " integer unknowns)");
  GreedyState g;
  g.C = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  g.C = 0.5 * (g.C + g.C.transpose());
  g.y = ldlt.solve(r);
  g.fixed.assign(n, 0);
  if (first_flip >= 0) {
    // Unknowns by how near a half-integer their relaxed value is (ties by index): for the first
    // ones both roundings cost about the same energy. The chosen one takes the integer on the
    // other side of its relaxed value from where the plain rounding puts it.
    const std::vector<long long> plain = GreedyState(g).round_rest(max_steps, {});
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    auto ambiguity = [&](int i) { return std::abs(g.y[i] - std::floor(g.y[i]) - 0.5); };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ambiguity(a) < ambiguity(b); });
    const int i = order[first_flip % n];
    g.fix(i, double(plain[i]) + (g.y[i] > double(plain[i]) ? 1.0 : -1.0), done_fraction);
  }
  std::vector<long long> out = g.round_rest(max_steps, done_fraction);
  if (steps) *steps = g.taken;
  return out;
}

}  // namespace dupin::param_detail
