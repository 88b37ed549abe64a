// CHOLMOD behind SparseCholesky (see sparse_cholesky.h).
#include "core/sparse_cholesky.h"

#include <SuiteSparse_config.h>
#include <cholmod.h>
#include <dlfcn.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <type_traits>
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

// Once per process, before the first factor: SuiteSparse's allocator table is global, and so is
// OpenMP's limit on active parallel regions. CHOLMOD's supernodal factorisation scatters its
// updates in OpenMP teams of a fixed four threads; on these factors that was slower than the
// calling thread alone (a 50k-triangle mesh's planarization 2.1 s against 1.7 s, on two cores),
// and the server's workers already use the cores. With no active level allowed every parallel
// region runs on its calling thread. (Looked up at run time: libgomp comes with CHOLMOD.)
void configure_process() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = huge_malloc;
    SuiteSparse_config.calloc_func = huge_calloc;
    if (auto* set_levels = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels")))
      set_levels(0);
  });
}

// A supernodal factor works through BLAS, and Debian's serial OpenBLAS shares its work buffers
// between threads: two factorisations at once were measured to give wrong results now and then.
// So BLAS is entered by one thread at a time; a simplicial factor calls no BLAS and takes no lock.
std::unique_lock<std::mutex> blas_lock(const cholmod_factor* L) {
  static std::mutex blas;
  return L && L->is_super ? std::unique_lock<std::mutex>(blas) : std::unique_lock<std::mutex>();
}

// A CHOLMOD view of the lower triangle of A (no copy); complex entries as CHOLMOD's interleaved
// complex (std::complex<double>'s layout), the matrix Hermitian.
template <class Scalar>
cholmod_sparse lower_view(Eigen::SparseMatrix<Scalar>& A) {
  A.makeCompressed();  // CHOLMOD reads packed columns (a no-op on the usual setFromTriplets result)
  cholmod_sparse s{};
  s.nrow = size_t(A.rows());
  s.ncol = size_t(A.cols());
  s.nzmax = size_t(A.nonZeros());
  s.p = A.outerIndexPtr();
  s.i = A.innerIndexPtr();
  s.x = A.valuePtr();
  s.stype = -1;
  s.itype = CHOLMOD_INT;
  s.xtype = std::is_same_v<Scalar, double> ? CHOLMOD_REAL : CHOLMOD_COMPLEX;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

// A CHOLMOD view of a dense column-major matrix (no copy).
cholmod_dense dense_view(const void* data, Eigen::Index rows, Eigen::Index cols, int xtype) {
  cholmod_dense d{};
  d.nrow = size_t(rows);
  d.ncol = size_t(cols);
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = const_cast<void*>(data);
  d.xtype = xtype;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace

struct SparseCholesky::State {
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  State() {
    configure_process();
    cholmod_start(&common);
    common.final_ll = 1;
    common.print = 0;
  }
  ~State() {
    if (L) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }

  // The order of the columns of a matrix (its compressed pattern a_outer, a_inner; n columns) by
  // nested dissection of its graph of blocks (two blocks are joined where any of their columns
  // meet); empty when that fails.
  std::vector<int> nested_dissection_order(int n, const int* a_outer, const int* a_inner, int block) {
    const int blocks = n / block;
    std::vector<int> outer(static_cast<size_t>(blocks) + 1, 0), inner, mark(static_cast<size_t>(blocks), -1);
    for (int b = 0; b < blocks; ++b) {
      for (int p = a_outer[block * b]; p < a_outer[block * (b + 1)]; ++p) {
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
    {
      // METIS draws its bisections from one random generator per process, reseeded on every
      // call: two orderings at once interleave its draws and come out different (and so do
      // the results, to the last bits), which the server's identical requests must not.
      static std::mutex metis;
      const std::lock_guard<std::mutex> lock(metis);
      if (cholmod_nested_dissection(&graph, nullptr, 0, block_order.data(), parent.data(), member.data(), &common) < 0)
        return {};
    }
    std::vector<int> column_order;
    column_order.reserve(nb * size_t(block));
    for (int b : block_order)
      for (int k = 0; k < block; ++k) column_order.push_back(block * b + k);
    return column_order;
  }

  template <class Scalar>
  bool analyze(Eigen::SparseMatrix<Scalar>& A, const CholeskyOptions& opt) {
    std::vector<int> order;
    if (opt.reuse_order && L && L->n == size_t(A.cols())) {
      const int* perm = static_cast<const int*>(L->Perm);
      order.assign(perm, perm + L->n);
    }
    if (L) cholmod_free_factor(&L, &common);
    cholmod_sparse view = lower_view(A);
    common.nmethods = 1;
    common.supernodal = opt.supernodal ? CHOLMOD_AUTO : CHOLMOD_SIMPLICIAL;
    if (order.empty() && opt.nested_dissection && opt.block > 0 && A.cols() % opt.block == 0)
      order = nested_dissection_order(int(A.cols()), A.outerIndexPtr(), A.innerIndexPtr(), opt.block);
    if (!order.empty()) {
      common.method[0].ordering = CHOLMOD_GIVEN;
      L = cholmod_analyze_p(&view, order.data(), nullptr, 0, &common);
    } else {
      common.method[0].ordering = CHOLMOD_AMD;
      L = cholmod_analyze(&view, &common);
    }
    return L != nullptr;
  }

  template <class Scalar>
  bool factorize(Eigen::SparseMatrix<Scalar>& A) {
    if (!L) return false;
    cholmod_sparse view = lower_view(A);
    {
      const auto lock = blas_lock(L);
      cholmod_factorize(&view, L, &common);
    }
    return common.status == CHOLMOD_OK && L->minor >= L->n;
  }

  // x = A⁻¹ b for b of `rows` × `cols` (column-major, CHOLMOD's `xtype`); false on failure.
  bool solve(const void* b, Eigen::Index rows, Eigen::Index cols, int xtype, void* x_out, size_t scalar_bytes) {
    if (!L) return false;
    cholmod_dense rhs = dense_view(b, rows, cols, xtype);
    cholmod_dense* x = nullptr;
    {
      const auto lock = blas_lock(L);
      x = cholmod_solve(CHOLMOD_A, L, &rhs, &common);
    }
    if (!x) return false;
    std::memcpy(x_out, x->x, size_t(rows) * size_t(cols) * scalar_bytes);
    cholmod_free_dense(&x, &common);
    return true;
  }
};

SparseCholesky::SparseCholesky() : state_(std::make_unique<State>()) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::analyze(SpMat& A, const CholeskyOptions& opt) { return state_->analyze(A, opt); }
bool SparseCholesky::analyze(Eigen::SparseMatrix<std::complex<double>>& A, const CholeskyOptions& opt) {
  return state_->analyze(A, opt);
}
bool SparseCholesky::factorize(SpMat& A) { return state_->factorize(A); }
bool SparseCholesky::factorize(Eigen::SparseMatrix<std::complex<double>>& A) { return state_->factorize(A); }

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x(b.rows(), b.cols());
  if (!state_->solve(b.data(), b.rows(), b.cols(), CHOLMOD_REAL, x.data(), sizeof(double))) return {};
  return x;
}

Eigen::VectorXcd SparseCholesky::solve_complex(const Eigen::VectorXcd& b) const {
  Eigen::VectorXcd x(b.size());
  if (!state_->solve(b.data(), b.size(), 1, CHOLMOD_COMPLEX, x.data(), sizeof(std::complex<double>))) return {};
  return x;
}

namespace {
// Column k of a factor L, from its diagonal down: rows[0] = k, values[0] = L(k, k).
struct FactorColumn {
  const int* rows;
  const double* values;
  int count;
};

// The columns of a simplicial or a supernodal LLᵀ factor (a supernode is a dense block of
// consecutive columns, column-major, over one list of rows).
class FactorColumns {
 public:
  explicit FactorColumns(const cholmod_factor* L) : L_(L) {
    if (!L->is_super) return;
    const int* super = static_cast<const int*>(L->super);
    supernode_of_.resize(L->n);
    for (size_t s = 0; s < L->nsuper; ++s)
      for (int k = super[s]; k < super[s + 1]; ++k) supernode_of_[size_t(k)] = int(s);
  }
  FactorColumn operator[](int k) const {
    if (!L_->is_super) {
      const int p = static_cast<const int*>(L_->p)[k];
      return {static_cast<const int*>(L_->i) + p, static_cast<const double*>(L_->x) + p,
              static_cast<const int*>(L_->nz)[k]};
    }
    const int s = supernode_of_[size_t(k)];
    const int c = k - static_cast<const int*>(L_->super)[s];  // column within the supernode
    const int* pi = static_cast<const int*>(L_->pi);
    const int nsrow = pi[s + 1] - pi[s];
    const double* block = static_cast<const double*>(L_->x) + static_cast<const int*>(L_->px)[s];
    return {static_cast<const int*>(L_->s) + pi[s] + c, block + size_t(c) * size_t(nsrow) + size_t(c), nsrow - c};
  }

 private:
  const cholmod_factor* L_;
  std::vector<int> supernode_of_;
};
}  // namespace

Eigen::SparseMatrix<double> SparseCholesky::lower_solve(const SpMat& B) const {
  const cholmod_factor* L = state_->L;
  const int n = int(B.rows());
  SpMat W(n, B.cols());
  if (!L || !L->is_ll || int(L->n) != n || L->xtype != CHOLMOD_REAL) return W;
  const int* perm = static_cast<const int*>(L->Perm);  // row k of P B is row perm[k] of B
  const FactorColumns column(L);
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
    // Forward substitution in column order.
    for (int k = first; k < n; ++k) {
      if (!touched[size_t(k)] || x[size_t(k)] == 0.0) continue;
      const FactorColumn col = column[k];
      const double xk = x[size_t(k)] /= col.values[0];
      for (int p = 1; p < col.count; ++p) {
        const int i = col.rows[p];
        x[size_t(i)] -= col.values[p] * xk;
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
bool SparseCholesky::supernodal() const { return state_->L && state_->L->is_super; }

}  // namespace dupin
