// Elimination of independent 3×3 blocks (see schur_complement.h). With A_ee = L Lᵀ per block
// and W = L⁻¹ A_er per coupling, the complement is A_rr − Σ Wᵀ W over each eliminated block's
// pairs of couplings, and both right-hand-side passes are a triangular solve per block.

#include "planarize/schur_complement.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace dupin::planarize_detail {

namespace {

// Pairs (key[i], value[i]) grouped by key (0 ≤ key < keys) with each group's values sorted and
// deduplicated: group g is value_out[begin[g] .. begin[g + 1]). A counting sort, then a sort
// within each (short) group.
void group_unique(int keys, const std::vector<int>& key, const std::vector<int>& value, std::vector<int>& begin,
                  std::vector<int>& value_out) {
  begin.assign(size_t(keys) + 1, 0);
  for (int k : key) ++begin[size_t(k) + 1];
  for (int g = 0; g < keys; ++g) begin[size_t(g) + 1] += begin[size_t(g)];
  std::vector<int> fill(begin.begin(), begin.end() - 1), grouped(key.size());
  for (size_t i = 0; i < key.size(); ++i) grouped[size_t(fill[size_t(key[i])]++)] = value[i];
  value_out.clear();
  value_out.reserve(grouped.size());
  int start = 0;
  for (int g = 0; g < keys; ++g) {
    auto first = grouped.begin() + start, last = grouped.begin() + begin[size_t(g) + 1];
    std::sort(first, last);
    start = begin[size_t(g) + 1];
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) value_out.push_back(*it);
    begin[size_t(g) + 1] = int(value_out.size());
  }
}

}  // namespace

bool SchurComplement::build_pattern(const LeastSquaresRows& rows, int unknowns, int eliminated) {
  if (eliminated <= 0 || eliminated % 3 != 0 || (unknowns - eliminated) % 3 != 0 || eliminated >= unknowns) return false;
  eliminated_ = eliminated;
  kept_ = unknowns - eliminated;
  const int blocks = eliminated / 3, kept_blocks = kept_ / 3, nr = rows.rows();
  auto kept_block = [&](int col) { return (col - eliminated) / 3; };

  // Each row's eliminated block (at most one), and each eliminated block's kept blocks.
  row_block_.assign(size_t(nr), -1);
  std::vector<int> pairs_e, pairs_k;  // (eliminated block, kept block) of every row entry
  for (int r = 0; r < nr; ++r) {
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p) {
      const int c = rows.col[p];
      if (c >= eliminated) continue;
      if (row_block_[r] >= 0 && row_block_[r] != c / 3) return false;  // two vertices in a row
      row_block_[r] = c / 3;
    }
    if (row_block_[r] < 0) continue;
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p)
      if (rows.col[p] >= eliminated) pairs_e.push_back(row_block_[r]), pairs_k.push_back(kept_block(rows.col[p]));
  }
  group_unique(blocks, pairs_e, pairs_k, coupling_begin_, coupling_block_);
  entry_coupling_.assign(rows.col.size(), -1);
  for (int r = 0; r < nr; ++r) {
    const int e = row_block_[r];
    if (e < 0) continue;
    const int* first = coupling_block_.data() + coupling_begin_[size_t(e)];
    const int* last = coupling_block_.data() + coupling_begin_[size_t(e) + 1];
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p)
      if (rows.col[p] >= eliminated)
        entry_coupling_[size_t(p)] = int(std::lower_bound(first, last, kept_block(rows.col[p])) - coupling_block_.data());
  }

  // The complement's pattern in 3×3 blocks: per kept block j, the blocks i > j that a row or a
  // pair of couplings of one eliminated block joins to it (sorted), below its diagonal block.
  std::vector<int> lower, upper;  // (j, i), i > j
  for (int r = 0; r < nr; ++r)
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p)
      for (int q = rows.row_begin[r]; q < rows.row_begin[r + 1]; ++q)
        if (rows.col[p] >= eliminated && rows.col[q] >= eliminated && kept_block(rows.col[p]) > kept_block(rows.col[q]))
          lower.push_back(kept_block(rows.col[q])), upper.push_back(kept_block(rows.col[p]));
  for (int e = 0; e < blocks; ++e)
    for (int a = coupling_begin_[size_t(e)]; a < coupling_begin_[size_t(e) + 1]; ++a)
      for (int b = coupling_begin_[size_t(e)]; b < coupling_begin_[size_t(e) + 1]; ++b)
        if (coupling_block_[size_t(a)] > coupling_block_[size_t(b)])
          lower.push_back(coupling_block_[size_t(b)]), upper.push_back(coupling_block_[size_t(a)]);
  std::vector<int> joined_begin, joined_block;
  group_unique(kept_blocks, lower, upper, joined_begin, joined_block);
  auto joined = [&](int j) { return joined_begin[size_t(j) + 1] - joined_begin[size_t(j)]; };
  // Scalar columns: column 3j+k holds rows 3j+k..3j+2, then each joined block's three rows;
  // written straight into S's arrays, the column starts first.
  S_.resize(kept_, kept_);
  int* s_outer = S_.outerIndexPtr();
  s_outer[0] = 0;
  for (int j = 0; j < kept_blocks; ++j)
    for (int k = 0; k < 3; ++k) s_outer[3 * j + k + 1] = s_outer[3 * j + k] + (3 - k) + 3 * joined(j);
  S_.resizeNonZeros(s_outer[kept_]);
  int* s_inner = S_.innerIndexPtr();
  for (int j = 0; j < kept_blocks; ++j)
    for (int k = 0; k < 3; ++k) {
      int* out = s_inner + s_outer[3 * j + k];
      for (int i = k; i < 3; ++i) *out++ = 3 * j + i;
      for (int b = joined_begin[size_t(j)]; b < joined_begin[size_t(j) + 1]; ++b)
        for (int i = 0; i < 3; ++i) *out++ = 3 * joined_block[size_t(b)] + i;
    }
  std::fill(S_.valuePtr(), S_.valuePtr() + S_.nonZeros(), 0.0);
  // The value index in S of row block i's first row (its diagonal row when i = j) in column 3j+k.
  auto block_slot = [&](int i, int j, int k) {
    const int base = s_outer[3 * j + k];
    if (i == j) return base;
    const int* first = joined_block.data() + joined_begin[size_t(j)];
    const int* last = joined_block.data() + joined_begin[size_t(j) + 1];
    return base + (3 - k) + 3 * int(std::lower_bound(first, last, i) - first);
  };
  // The value index in S of the scalar entry (r, c), r ≥ c, of the kept columns.
  auto slot = [&](int r, int c) {
    const int i = r / 3, j = c / 3, k = c % 3;
    return block_slot(i, j, k) + (i == j ? r - c : r - 3 * i);
  };

  row_pair_slot_.clear();
  for (int r = 0; r < nr; ++r)
    for (int p = rows.row_begin[r]; p < rows.row_begin[r + 1]; ++p)
      for (int q = rows.row_begin[r]; q < rows.row_begin[r + 1]; ++q)
        if (rows.col[p] >= eliminated && rows.col[q] >= eliminated && rows.col[p] >= rows.col[q])
          row_pair_slot_.push_back(slot(rows.col[p] - eliminated, rows.col[q] - eliminated));

  pair_begin_.assign(size_t(blocks) + 1, 0);
  pair_slot_.clear();
  for (int e = 0; e < blocks; ++e) {
    for (int a = coupling_begin_[size_t(e)]; a < coupling_begin_[size_t(e) + 1]; ++a)
      for (int b = coupling_begin_[size_t(e)]; b < coupling_begin_[size_t(e) + 1]; ++b) {
        const int hi = coupling_block_[size_t(a)], lo = coupling_block_[size_t(b)];
        if (hi < lo) continue;
        for (int k = 0; k < 3; ++k) pair_slot_.push_back(block_slot(hi, lo, k));
      }
    pair_begin_[size_t(e) + 1] = int(pair_slot_.size());
  }
  diagonal_.resize(size_t(blocks));
  coupling_.resize(coupling_block_.size());
  return true;
}

bool SchurComplement::assemble(const LeastSquaresRows& rows, double eps2) {
  double* s = S_.valuePtr();
  std::fill(s, s + S_.nonZeros(), 0.0);
  for (int c = 0; c < kept_; ++c) s[S_.outerIndexPtr()[c]] = eps2;  // a column starts at its diagonal
  for (auto& D : diagonal_) D = eps2 * Eigen::Matrix3d::Identity();
  for (auto& B : coupling_) B.setZero();

  // JᵀJ row by row: A_ee (per eliminated block), A_er (per coupling), A_rr (into S).
  size_t pair = 0;
  for (int r = 0; r < rows.rows(); ++r) {
    const int begin = rows.row_begin[r], end = rows.row_begin[r + 1], e = row_block_[size_t(r)];
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    if (e >= 0)
      for (int p = begin; p < end; ++p)
        if (rows.col[p] < eliminated_) a[rows.col[p] - 3 * e] += rows.val[p];
    if (e >= 0) diagonal_[size_t(e)] += a * a.transpose();
    for (int p = begin; p < end; ++p) {
      if (rows.col[p] < eliminated_) continue;
      if (e >= 0) coupling_[size_t(entry_coupling_[size_t(p)])].col((rows.col[p] - eliminated_) % 3) += rows.val[p] * a;
      for (int q = begin; q < end; ++q)
        if (rows.col[q] >= eliminated_ && rows.col[p] >= rows.col[q]) s[row_pair_slot_[pair++]] += rows.val[p] * rows.val[q];
    }
  }

  // Elimination: S −= (L⁻¹ A_er)ᵀ (L⁻¹ A_er) over each block's pairs of couplings.
  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    const Eigen::LLT<Eigen::Matrix3d> llt(diagonal_[size_t(e)]);
    if (llt.info() != Eigen::Success) return false;
    diagonal_[size_t(e)] = llt.matrixL();
    for (int q = coupling_begin_[size_t(e)]; q < coupling_begin_[size_t(e) + 1]; ++q)
      coupling_[size_t(q)] = llt.matrixL().solve(coupling_[size_t(q)]);
    int slot = pair_begin_[size_t(e)];
    for (int ia = coupling_begin_[size_t(e)]; ia < coupling_begin_[size_t(e) + 1]; ++ia)
      for (int ib = coupling_begin_[size_t(e)]; ib < coupling_begin_[size_t(e) + 1]; ++ib) {
        const int hi = coupling_block_[size_t(ia)], lo = coupling_block_[size_t(ib)];
        if (hi < lo) continue;
        const Eigen::Matrix3d block = coupling_[size_t(ia)].transpose() * coupling_[size_t(ib)];  // (row of hi, column of lo)
        for (int k = 0; k < 3; ++k, ++slot) {
          double* col = s + pair_slot_[size_t(slot)];
          for (int i = (hi == lo ? k : 0), j = 0; i < 3; ++i, ++j) col[j] -= block(i, k);
        }
      }
  }
  return true;
}

Eigen::VectorXd SchurComplement::reduce(const Eigen::VectorXd& b) const {
  Eigen::VectorXd r = b.tail(kept_);
  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    const Eigen::Vector3d y = diagonal_[size_t(e)].triangularView<Eigen::Lower>().solve(b.segment<3>(3 * e));
    for (int q = coupling_begin_[size_t(e)]; q < coupling_begin_[size_t(e) + 1]; ++q)
      r.segment<3>(3 * coupling_block_[size_t(q)]) -= coupling_[size_t(q)].transpose() * y;
  }
  return r;
}

Eigen::VectorXd SchurComplement::expand(const Eigen::VectorXd& b, const Eigen::VectorXd& x_reduced) const {
  Eigen::VectorXd x(eliminated_ + kept_);
  x.tail(kept_) = x_reduced;
  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    const auto L = diagonal_[size_t(e)].triangularView<Eigen::Lower>();
    Eigen::Vector3d y = L.solve(b.segment<3>(3 * e));
    for (int q = coupling_begin_[size_t(e)]; q < coupling_begin_[size_t(e) + 1]; ++q)
      y -= coupling_[size_t(q)] * x_reduced.segment<3>(3 * coupling_block_[size_t(q)]);
    x.segment<3>(3 * e) = L.transpose().solve(y);
  }
  return x;
}

}  // namespace dupin::planarize_detail
