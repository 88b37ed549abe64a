// CHOLMOD behind SparseCholesky (see sparse_cholesky.h).
#include "core/sparse_cholesky.h"

#include <SuiteSparse_config.h>
#include <cholmod.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace dupin {
namespace {
using SpMat = Eigen::SparseMatrix<double>;

constexpr size_t kHugePage = size_t(1) << 21;

// Blocks of a huge page and more start on a huge-page boundary and are advised as huge; free()
// and realloc() take them like any other (posix_memalign's blocks are malloc's).
void* huge_malloc(size_t bytes) {
  if (bytes < kHugePage) return std::malloc(bytes);
  const size_t rounded = (bytes + kHugePage - 1) & ~(kHugePage - 1);
  void* p = nullptr;
  if (posix_memalign(&p, kHugePage, rounded) != 0) return nullptr;
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP it changes nothing
  return p;
}

void* huge_calloc(size_t count, size_t size) {
  if (size != 0 && count > size_t(-1) / size) return nullptr;
  const size_t bytes = count * size;
  if (bytes < kHugePage) return std::calloc(count, size);
  void* p = huge_malloc(bytes);
  if (p) std::memset(p, 0, bytes);
  return p;
}

// SuiteSparse's allocator table is global: set once per process, before the first factor.
void use_huge_pages() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = huge_malloc;
    SuiteSparse_config.calloc_func = huge_calloc;
  });
}

// A CHOLMOD view of the lower triangle of A (no copy).
cholmod_sparse lower_view(SpMat& A) {
  cholmod_sparse s{};
  s.nrow = size_t(A.rows());
  s.ncol = size_t(A.cols());
  s.nzmax = size_t(A.nonZeros());
  s.p = A.outerIndexPtr();
  s.i = A.innerIndexPtr();
  s.x = A.valuePtr();
  s.stype = -1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

}  // namespace

struct SparseCholesky::State {
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  State() {
    use_huge_pages();
    cholmod_start(&common);
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = 1;
    common.print = 0;
  }
  ~State() {
    if (L) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }

  // The order of A's columns by nested dissection of its graph of blocks (a block's columns
  // share their pattern, so its first column stands for it); empty when that fails.
  std::vector<int> nested_dissection_order(const SpMat& A, int block) {
    const int blocks = int(A.cols()) / block;
    std::vector<int> outer(static_cast<size_t>(blocks) + 1, 0), inner, mark(static_cast<size_t>(blocks), -1);
    const int* a_outer = A.outerIndexPtr();
    const int* a_inner = A.innerIndexPtr();
    for (int b = 0; b < blocks; ++b) {
      for (int p = a_outer[block * b]; p < a_outer[block * b + 1]; ++p) {
        const int r = a_inner[p] / block;
        if (mark[size_t(r)] != b) mark[size_t(r)] = b, inner.push_back(r);
      }
      outer[size_t(b) + 1] = int(inner.size());
    }
    cholmod_sparse graph{};
    graph.nrow = graph.ncol = size_t(blocks);
    graph.nzmax = inner.size();
    graph.p = outer.data();
    graph.i = inner.data();
    graph.stype = -1;
    graph.itype = CHOLMOD_INT;
    graph.xtype = CHOLMOD_PATTERN;
    graph.dtype = CHOLMOD_DOUBLE;
    graph.sorted = 0;
    graph.packed = 1;
    // Parts below this many blocks are left to CAMD: fewer bisections, a cheaper order, and
    // within 5 % of the default's flops (measured on a 50k-triangle mesh).
    common.method[0].nd_small = 1000;
    const size_t nb = size_t(blocks);
    std::vector<int> block_order(nb), parent(nb), member(nb);
    if (cholmod_nested_dissection(&graph, nullptr, 0, block_order.data(), parent.data(), member.data(), &common) < 0)
      return {};
    std::vector<int> column_order;
    column_order.reserve(nb * size_t(block));
    for (int b : block_order)
      for (int k = 0; k < block; ++k) column_order.push_back(block * b + k);
    return column_order;
  }
};

SparseCholesky::SparseCholesky() : state_(std::make_unique<State>()) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::analyze(SpMat& A, const CholeskyOptions& opt) {
  auto& s = *state_;
  if (s.L) cholmod_free_factor(&s.L, &s.common);
  cholmod_sparse view = lower_view(A);
  s.common.nmethods = 1;
  std::vector<int> order;
  if (opt.nested_dissection && opt.block > 0 && A.cols() % opt.block == 0)
    order = s.nested_dissection_order(A, opt.block);
  if (!order.empty()) {
    s.common.method[0].ordering = CHOLMOD_GIVEN;
    s.L = cholmod_analyze_p(&view, order.data(), nullptr, 0, &s.common);
  } else {
    s.common.method[0].ordering = CHOLMOD_AMD;
    s.L = cholmod_analyze(&view, &s.common);
  }
  return s.L != nullptr;
}

bool SparseCholesky::factorize(SpMat& A) {
  auto& s = *state_;
  if (!s.L) return false;
  cholmod_sparse view = lower_view(A);
  cholmod_factorize(&view, s.L, &s.common);
  return s.common.status == CHOLMOD_OK && s.L->minor >= s.L->n;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  auto& s = *state_;
  if (!s.L) return {};
  cholmod_dense rhs{};
  rhs.nrow = size_t(b.rows());
  rhs.ncol = size_t(b.cols());
  rhs.nzmax = rhs.nrow * rhs.ncol;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, s.L, &rhs, &s.common);
  if (!x) return {};
  Eigen::MatrixXd out = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), b.rows(), b.cols());
  cholmod_free_dense(&x, &s.common);
  return out;
}

Eigen::SparseMatrix<double> SparseCholesky::lower_solve(const SpMat& B) const {
  const cholmod_factor* L = state_->L;
  const int n = int(B.rows());
  SpMat W(n, B.cols());
  if (!L || L->is_super || !L->is_ll || int(L->n) != n) return W;
  const int* perm = static_cast<const int*>(L->Perm);  // row k of P B is row perm[k] of B
  const int* col_begin = static_cast<const int*>(L->p);
  const int* col_count = static_cast<const int*>(L->nz);
  const int* row = static_cast<const int*>(L->i);
  const double* value = static_cast<const double*>(L->x);
  std::vector<int> position_of(static_cast<size_t>(n));  // row of B → its row in P B
  for (int k = 0; k < n; ++k) position_of[size_t(perm[k])] = k;
  std::vector<Eigen::Triplet<double>> out;
  std::vector<double> x(static_cast<size_t>(n), 0.0);
  std::vector<uint8_t> touched(static_cast<size_t>(n), 0);
  std::vector<int> rows;
  for (int j = 0; j < B.cols(); ++j) {
    rows.clear();
    int first = n;
    for (SpMat::InnerIterator it(B, j); it; ++it) {
      const int k = position_of[size_t(it.row())];
      x[size_t(k)] += it.value();
      if (!touched[size_t(k)]) touched[size_t(k)] = 1, rows.push_back(k);
      first = std::min(first, k);
    }
    // Forward substitution in column order; a simplicial column starts with its diagonal.
    for (int k = first; k < n; ++k) {
      if (!touched[size_t(k)] || x[size_t(k)] == 0.0) continue;
      const int p0 = col_begin[k], p1 = p0 + col_count[k];
      const double xk = x[size_t(k)] /= value[p0];
      for (int p = p0 + 1; p < p1; ++p) {
        const int i = row[p];
        x[size_t(i)] -= value[p] * xk;
        if (!touched[size_t(i)]) touched[size_t(i)] = 1, rows.push_back(i);
      }
    }
    for (int i : rows) {
      if (x[size_t(i)] != 0.0) out.emplace_back(i, j, x[size_t(i)]);
      x[size_t(i)] = 0.0;
      touched[size_t(i)] = 0;
    }
  }
  W.setFromTriplets(out.begin(), out.end());
  return W;
}

double SparseCholesky::flops() const { return state_->common.fl; }
double SparseCholesky::nonzeros() const { return state_->common.lnz; }
bool SparseCholesky::analyzed() const { return state_->L != nullptr; }

}  // namespace dupin
