// Integer side of the mixed-integer Poisson problem (Bommes et al. 2009 MIQ, Nieser et al. 2012):
// exact elimination of the integer closure constraints and greedy rounding. Internal to param.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

namespace dupin::param_detail {

using IntRow = std::vector<std::pair<int, long long>>;  //!< sparse (index, coefficient), sorted

//! The lattice of integer solutions of homogeneous constraints Σ c_u x_u = 0 (c ∈ ℤ), kept as
//! x_u = Σ_j E_uj y_j over free integer variables y. Pivots only on ±1 coefficients (so integer
//! y give integer x and every integer solution is reached); rows without a unit coefficient are
//! reduced by unimodular changes of variables (Euclid) first.
class IntegerSpace {
 public:
  explicit IntegerSpace(int num_unknowns);
  //! Adds Σ row = 0; tries the unknowns in `preferred` as pivots first (if still free).
  void add_constraint(const IntRow& row, const std::vector<int>& preferred = {});
  //! Renumbers the surviving free variables 0 … num_free()−1; call once after the constraints.
  void finalize();
  int num_free() const { return num_free_; }
  int num_unknowns() const { return static_cast<int>(expr_.size()); }
  const IntRow& expression(int u) const { return expr_[u]; }

 private:
  void substitute(int y, const IntRow& replacement);  // y := replacement (over other y)
  std::vector<IntRow> expr_;
  std::vector<int> alive_;  // per original y: 1 while free
  int num_free_ = 0;
};

//! Greedy MIQ rounding of min yᵀSy − 2rᵀy (S SPD): repeatedly fixes the variable closest to an
//! integer and updates the others exactly (rank-one update of S⁻¹). After `max_steps` single
//! steps (−1: no cap) the rest is rounded at once. Returns integer values; *steps = #steps taken.
//! `done_fraction` (may be empty) hears the fraction of the variables fixed after each step.
//! `first_flip` ≥ 0 (a layout alternative): before the greedy steps, the unknown whose relaxed
//! value is the first_flip-th nearest a half-integer (mod n) is fixed at the integer on the other
//! side of that value from where the plain rounding puts it, so the result always differs.
std::vector<long long> greedy_round(const Eigen::MatrixXd& S, const Eigen::VectorXd& r,
                                    int max_steps, int* steps,
                                    const std::function<void(double)>& done_fraction = {}, int first_flip = -1);

}  // namespace dupin::param_detail
