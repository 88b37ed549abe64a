// Elimination of independent 3×3 blocks (see schur_complement.h). With A_ee = L Lᵀ per block
// and W = L⁻¹ A_er per coupling, the complement is A_rr − Σ Wᵀ W over each eliminated block's
// pairs of couplings, and both right-hand-side passes are a triangular solve per block.

#include "planarize/schur_complement.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <utility>

namespace dupin::planarize_detail {
namespace {

// The index of row `row` among column `col`'s values, or -1.
int find_slot(const Eigen::SparseMatrix<double>& A, int col, int row) {
  const int* inner = A.innerIndexPtr();
  const int* begin = inner + A.outerIndexPtr()[col];
  const int* end = inner + A.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return it != end && *it == row ? int(it - inner) : -1;
}

}  // namespace

bool SchurComplement::build_pattern(const Eigen::SparseMatrix<double>& A, int eliminated) {
  const int n = int(A.cols());
  if (eliminated <= 0 || eliminated % 3 != 0 || (n - eliminated) % 3 != 0 || eliminated >= n) return false;
  eliminated_ = eliminated;
  kept_ = n - eliminated;
  const int blocks = eliminated / 3;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();

  // Each eliminated column holds its block's own rows, then whole 3-row blocks of kept rows,
  // the same ones in the block's three columns.
  coupling_begin_.assign(size_t(blocks) + 1, 0);
  couplings_.clear();
  diagonal_slot_.assign(size_t(blocks) * 6, -1);
  for (int e = 0; e < blocks; ++e) {
    int first_kept[3];
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * e + k;
      int p = outer[c];
      while (p < outer[c + 1] && inner[p] < 3 * e + 3) ++p;
      first_kept[k] = p;
      if (p < outer[c + 1] && inner[p] < eliminated) return false;  // coupled to another block
    }
    const int count = outer[3 * e + 1] - first_kept[0];
    for (int k = 1; k < 3; ++k)
      if (outer[3 * e + k + 1] - first_kept[k] != count) return false;
    if (count % 3 != 0) return false;
    for (int q = 0; q < count; q += 3) {
      Coupling cp{};
      const int row = inner[first_kept[0] + q];
      if ((row - eliminated) % 3 != 0) return false;
      cp.kept_block = (row - eliminated) / 3;
      for (int k = 0; k < 3; ++k) {
        cp.slot[k] = first_kept[k] + q;
        for (int i = 0; i < 3; ++i)
          if (inner[cp.slot[k] + i] != row + i) return false;
      }
      couplings_.push_back(cp);
    }
    coupling_begin_[e + 1] = int(couplings_.size());
    int d = 0;
    for (int k = 0; k < 3; ++k)
      for (int i = k; i < 3; ++i) diagonal_slot_[size_t(6 * e + d++)] = find_slot(A, 3 * e + k, 3 * e + i);
  }

  // The complement's pattern in 3×3 blocks: per kept block j, the blocks i ≥ j that the kept
  // part of A or a pair of couplings of one eliminated block joins to it (sorted, j first).
  const int kept_blocks = kept_ / 3;
  std::vector<int> touch_begin(size_t(kept_blocks) + 1, 0), touching(couplings_.size());
  for (const Coupling& cp : couplings_) ++touch_begin[size_t(cp.kept_block) + 1];
  for (int j = 0; j < kept_blocks; ++j) touch_begin[size_t(j) + 1] += touch_begin[size_t(j)];
  {
    std::vector<int> fill(touch_begin.begin(), touch_begin.end() - 1);
    for (int e = 0; e < blocks; ++e)
      for (int q = coupling_begin_[e]; q < coupling_begin_[e + 1]; ++q) touching[size_t(fill[size_t(couplings_[q].kept_block)]++)] = e;
  }
  std::vector<int> row_block_begin(size_t(kept_blocks) + 1, 0), row_blocks, mark(size_t(kept_blocks), -1);
  for (int j = 0; j < kept_blocks; ++j) {
    const size_t first = row_blocks.size();
    mark[size_t(j)] = j;
    row_blocks.push_back(j);
    auto add = [&](int i) {
      if (i > j && mark[size_t(i)] != j) mark[size_t(i)] = j, row_blocks.push_back(i);
    };
    for (int c = eliminated + 3 * j; c < eliminated + 3 * j + 3; ++c)
      for (int p = outer[c]; p < outer[c + 1]; ++p) add((inner[p] - eliminated) / 3);
    for (int t = touch_begin[size_t(j)]; t < touch_begin[size_t(j) + 1]; ++t) {
      const int e = touching[size_t(t)];
      for (int q = coupling_begin_[e]; q < coupling_begin_[e + 1]; ++q) add(couplings_[q].kept_block);
    }
    std::sort(row_blocks.begin() + long(first) + 1, row_blocks.end());
    row_block_begin[size_t(j) + 1] = int(row_blocks.size());
  }
  // Scalar columns: column 3j+k holds rows 3j+k..3j+2, then each further block's three rows.
  std::vector<int> s_outer(size_t(kept_) + 1, 0), s_inner;
  for (int j = 0; j < kept_blocks; ++j) {
    const int m = row_block_begin[size_t(j) + 1] - row_block_begin[size_t(j)];
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * j + k;
      s_outer[size_t(c) + 1] = s_outer[size_t(c)] + (3 - k) + 3 * (m - 1);
      for (int i = k; i < 3; ++i) s_inner.push_back(3 * j + i);
      for (int b = row_block_begin[size_t(j)] + 1; b < row_block_begin[size_t(j) + 1]; ++b)
        for (int i = 0; i < 3; ++i) s_inner.push_back(3 * row_blocks[size_t(b)] + i);
    }
  }
  const std::vector<double> zeros(s_inner.size(), 0.0);
  S_ = Eigen::Map<const Eigen::SparseMatrix<double>>(kept_, kept_, int(s_inner.size()), s_outer.data(), s_inner.data(),
                                                     zeros.data());
  S_.makeCompressed();
  // The value index in S of row block i's first row (its diagonal row when i = j) in column 3j+k.
  auto block_slot = [&](int i, int j, int k) {
    const int base = s_outer[size_t(3 * j + k)];
    if (i == j) return base;
    const int* list = row_blocks.data() + row_block_begin[size_t(j)];
    const int pos = int(std::lower_bound(list + 1, list + (row_block_begin[size_t(j) + 1] - row_block_begin[size_t(j)]), i) - list);
    return base + (3 - k) + 3 * (pos - 1);
  };

  kept_slot_.assign(size_t(outer[n] - outer[eliminated]), -1);
  for (int c = eliminated; c < n; ++c) {
    const int j = (c - eliminated) / 3, k = (c - eliminated) % 3;
    for (int p = outer[c]; p < outer[c + 1]; ++p) {
      const int r = inner[p] - eliminated, i = r / 3;
      kept_slot_[size_t(p - outer[eliminated])] = block_slot(i, j, k) + (i == j ? r - 3 * j - k : r - 3 * i);
    }
  }

  // Where each pair's block lies in S, per column of the lower block.
  pair_begin_.assign(size_t(blocks) + 1, 0);
  pair_slot_.clear();
  for (int e = 0; e < blocks; ++e) {
    for (int a = coupling_begin_[e]; a < coupling_begin_[e + 1]; ++a)
      for (int b = coupling_begin_[e]; b < coupling_begin_[e + 1]; ++b) {
        const int hi = couplings_[a].kept_block, lo = couplings_[b].kept_block;
        if (hi < lo) continue;
        for (int k = 0; k < 3; ++k) pair_slot_.push_back(block_slot(hi, lo, k));
      }
    pair_begin_[e + 1] = int(pair_slot_.size());
  }
  factor_.resize(size_t(blocks));
  scaled_.resize(couplings_.size());
  return true;
}

bool SchurComplement::assemble(const Eigen::SparseMatrix<double>& A) {
  const double* a = A.valuePtr();
  double* s = S_.valuePtr();
  std::fill(s, s + S_.nonZeros(), 0.0);
  const int first = A.outerIndexPtr()[eliminated_];
  for (size_t p = 0; p < kept_slot_.size(); ++p) s[kept_slot_[p]] = a[size_t(first) + p];

  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
    int d = 0;
    for (int k = 0; k < 3; ++k)
      for (int i = k; i < 3; ++i, ++d) {
        const int slot = diagonal_slot_[size_t(6 * e + d)];
        D(i, k) = D(k, i) = slot >= 0 ? a[slot] : 0.0;
      }
    const Eigen::LLT<Eigen::Matrix3d> llt(D);
    if (llt.info() != Eigen::Success) return false;
    factor_[size_t(e)] = llt.matrixL();
    for (int q = coupling_begin_[e]; q < coupling_begin_[e + 1]; ++q) {
      Eigen::Matrix3d Bt;  // A_er: rows of block e, columns of the kept block
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) Bt(k, i) = a[couplings_[q].slot[k] + i];
      scaled_[size_t(q)] = llt.matrixL().solve(Bt);
    }
    int pair = pair_begin_[e];
    for (int ia = coupling_begin_[e]; ia < coupling_begin_[e + 1]; ++ia)
      for (int ib = coupling_begin_[e]; ib < coupling_begin_[e + 1]; ++ib) {
        const int hi = couplings_[ia].kept_block, lo = couplings_[ib].kept_block;
        if (hi < lo) continue;
        const Eigen::Matrix3d block = scaled_[size_t(ia)].transpose() * scaled_[size_t(ib)];  // (row of hi, column of lo)
        for (int k = 0; k < 3; ++k, ++pair) {
          double* col = s + pair_slot_[size_t(pair)];
          for (int i = (hi == lo ? k : 0), r = 0; i < 3; ++i, ++r) col[r] -= block(i, k);
        }
      }
  }
  return true;
}

Eigen::VectorXd SchurComplement::reduce(const Eigen::VectorXd& b) const {
  Eigen::VectorXd r = b.tail(kept_);
  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    const Eigen::Vector3d y = factor_[size_t(e)].triangularView<Eigen::Lower>().solve(b.segment<3>(3 * e));
    for (int q = coupling_begin_[e]; q < coupling_begin_[e + 1]; ++q)
      r.segment<3>(3 * couplings_[q].kept_block) -= scaled_[size_t(q)].transpose() * y;
  }
  return r;
}

Eigen::VectorXd SchurComplement::expand(const Eigen::VectorXd& b, const Eigen::VectorXd& x_reduced) const {
  Eigen::VectorXd x(eliminated_ + kept_);
  x.tail(kept_) = x_reduced;
  const int blocks = eliminated_ / 3;
  for (int e = 0; e < blocks; ++e) {
    const auto L = factor_[size_t(e)].triangularView<Eigen::Lower>();
    Eigen::Vector3d y = L.solve(b.segment<3>(3 * e));
    for (int q = coupling_begin_[e]; q < coupling_begin_[e + 1]; ++q)
      y -= scaled_[size_t(q)] * x_reduced.segment<3>(3 * couplings_[q].kept_block);
    x.segment<3>(3 * e) = L.transpose().solve(y);
  }
  return x;
}

}  // namespace dupin::planarize_detail
