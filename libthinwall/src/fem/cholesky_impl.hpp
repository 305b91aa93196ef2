// The inside of SparseCholesky shared by its four files (cholesky_analysis.cpp,
// cholesky_numeric.cpp, cholesky_solve.cpp, cholesky_selinv.cpp): the CHOLMOD factor in its
// supernodal layout, the elimination tree split for threads, per-thread buffers.
#pragma once
#include <cholmod.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fem/cholesky.hpp"

extern "C" {
void dtrtri_(const char* uplo, const char* diag, const int* n, double* a, const int* lda, int* info,
             size_t uplo_len, size_t diag_len);
void dlauum_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t uplo_len);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t uplo_len);
void dsytrf_rk_(const char* uplo, const int* n, double* a, const int* lda, double* e, int* ipiv, double* work,
                const int* lwork, int* info, size_t uplo_len);
}

namespace tw::fem {
namespace cholesky_detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A cholmod_common set up the way every call of ours needs it (silent, supernodal, METIS).
inline void start_common(cholmod_common& c) {
  cholmod_l_start(&c);
  c.print = 0;  // never print: errors are reported through tw::Error
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_METIS;
  c.postorder = 1;
}

// One solve's CHOLMOD state: a thread never shares it while a solve runs.
struct SolveWorkspace {
  cholmod_common common;
  cholmod_dense* x = nullptr;
  cholmod_dense* stage = nullptr;  // the first system's result when a call runs two
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  SolveWorkspace() { start_common(common); }
  ~SolveWorkspace() {
    cholmod_l_free_dense(&x, &common);
    cholmod_l_free_dense(&stage, &common);
    cholmod_l_free_dense(&y, &common);
    cholmod_l_free_dense(&e, &common);
    cholmod_l_finish(&common);
  }
};

// Per-thread dense buffers of the selected inversion.
struct SelInvBuffers {
  std::vector<double> inv_diag, y, zrr;
  std::vector<int64_t> pos, ends;
};

// Rows [begin, end) below a supernode's diagonal block that are columns of one ancestor; the
// places of rows b >= begin in that ancestor's row list are at pos[offset + b].
struct UpdateRun {
  int64_t begin, end, ancestor, offset;
};

// Per-thread buffers of the numeric factorization.
struct FactorBuffers {
  std::vector<double> update, inverse;
  std::vector<UpdateRun> runs;
  std::vector<int64_t> pos, ends;
  std::vector<double> scaled, subdiagonal, work;  // LDL^T: W = L_RJ D, D's subdiagonal, dsytrf_rk's work
  std::vector<int> pivots;                        // LDL^T: dsytrf_rk's interchanges
};

// The supernodal elimination tree, postordered (a parent after its children; the subtree of sn
// is [first[sn], sn]), split for the threads: the top (large supernodes, few of them
// independent) runs in order with multithreaded BLAS; below it, whole subtrees go to the threads.
struct SupernodeTree {
  std::vector<int64_t> parent, first;
  std::vector<double> work;          // flops of each supernode's step
  double total = 0;                  // of the whole tree
  std::vector<int64_t> top;          // descending: each after its parent
  std::vector<int64_t> subtrees;     // roots, largest subtree first
};

// below = below L^-T for the r x nc block `below` (leading dimension ldb) and the lower
// triangular nc x nc L (leading dimension ldd; unit: its diagonal taken as 1). inverse is scratch.
void solve_below(double* below, int64_t r, int64_t ldb, const double* diag, int64_t ldd, int64_t nc, bool unit,
                 std::vector<double>& inverse);

// Throws std::bad_alloc or TW_ERR_INTERNAL for a failed CHOLMOD call.
[[noreturn]] void throw_cholmod(const cholmod_common& c, const char* what);

// Checks the shape, order and finiteness of a lower-triangle CSC matrix.
void check_lower(const LowerCsc& a);

// Flops of one supernode's factorization step (nc columns, r rows below its diagonal block):
// potrf, the solve for L_RJ, the update L_RJ L_RJ^T (lower half).
inline double factor_step_flops(double nc, double r) { return nc * nc * nc / 3 + r * nc * nc + r * r * nc + 1; }

// Flops of one supernode's selected-inversion step: trtri + lauum, trmm, symm, the lower half
// of Y^T Z_RJ, and the gather of Z_RR.
inline double inversion_step_flops(double nc, double r) {
  return 2 * nc * nc * nc / 3 + 2 * r * nc * nc + 2 * r * r * nc + r * r + 1;
}

// The symbolic analysis of one pattern, shared by every live factorization of it
// (cholesky_analysis.cpp).
struct SymbolicAnalysis;

// A CHOLMOD view (no copy) of a sorted, packed lower triangle with int64 indices; values NULL
// makes it a pattern.
inline cholmod_sparse lower_view(int64_t n, size_t nzmax, int64_t* colptr, int64_t* rowind, double* values) {
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<size_t>(n);
  view.nzmax = nzmax;
  view.p = colptr;
  view.i = rowind;
  view.x = values;
  view.stype = -1;
  view.itype = CHOLMOD_LONG;
  view.xtype = values ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

}  // namespace cholesky_detail

struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  int32_t n = 0;
  double symbolic_seconds = 0, numeric_seconds = 0;
  std::shared_ptr<cholesky_detail::SymbolicAnalysis> analysis;  // this pattern's, shared with other factors of it
  bool reused_analysis = false;
  std::vector<int64_t> inverse_perm;  // original equation -> position in elimination order
  std::vector<int64_t> super_of;      // position in elimination order -> supernode
  std::vector<int64_t> pattern_colptr;  // the pattern of A the analysis was made for (refactor
  std::vector<int32_t> pattern_rowind;  // checks new values come on the same one)
  bool factored = false;                // false until a factorization succeeded
  bool indefinite = false;              // the factor is refactor_indefinite's LDL^T, not LL^T
  // LDL^T only: position k1 + i of a supernode (first column k1) holds, after the in-block
  // pivoting, its column k1 + block_order[k1 + i]; d_subdiagonal[k] is D(k + 1, k) where a 2x2
  // block of D starts at k, else 0 (D's diagonal is the diagonal of L's blocks, L unit inside).
  std::vector<int32_t> block_order;
  std::vector<double> d_subdiagonal;
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<cholesky_detail::SolveWorkspace>> pool;

  Impl() { cholesky_detail::start_common(common); }
  ~Impl() {
    pool.clear();
    cholmod_l_free_factor(&factor, &common);
    cholmod_l_finish(&common);
  }

  const int64_t* super() const { return static_cast<const int64_t*>(factor->super); }
  const int64_t* pi() const { return static_cast<const int64_t*>(factor->pi); }
  const int64_t* px() const { return static_cast<const int64_t*>(factor->px); }
  const int64_t* s() const { return static_cast<const int64_t*>(factor->s); }
  const double* x() const { return static_cast<const double*>(factor->x); }
  int64_t nsuper() const { return static_cast<int64_t>(factor->nsuper); }

  // Throws TW_ERR_INTERNAL naming `what` when no factorization has succeeded (a failed refactor).
  void require_factor(const char* what) const {
    if (!factored) throw Error(Status::internal, std::string("SparseCholesky::") + what + ": no valid factorization (the last one failed)");
  }
  // Symbolic analysis of a's pattern plus extra (METIS order, supernodes), L allocated.
  void analyse(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra);
  // Checks a (check_lower) and that it has the analysed pattern (else TW_ERR_INVALID_ARGUMENT).
  void check_pattern(const LowerCsc& a) const;
  // Numeric factorization of a (the analysed pattern) with the pivot check; sets factored.
  void factor_values(const LowerCsc& a, int threads);
  // Offset of entry (i, j) of the inverse (original numbering) in the layout of L, -1 if absent.
  int64_t locate(int32_t i, int32_t j) const;
  // rows[a..r) are sorted rows below some supernode's diagonal block, rows[a] a column of
  // ancestor anc: pos[b] becomes the place of rows[b] in anc's row list, for b in [a, r), and
  // ends[b] the end of the stretch of b where those places are consecutive (so a scatter or
  // gather moves contiguous pieces). Returns the end of the run of rows that are anc's columns.
  int64_t ancestor_positions(const int64_t* rows, int64_t a, int64_t r, int64_t anc, int64_t* pos,
                             int64_t* ends) const;
  // The supernodal elimination tree with the work of each supernode (flops(nc, r)), split for
  // `threads` threads (cholesky_detail::SupernodeTree).
  cholesky_detail::SupernodeTree split_tree(int threads, double (*flops)(double nc, double r)) const;
  // Numeric factorization of a (original numbering) into factor->x, CHOLMOD's supernodal LL^T
  // layout: independent subtrees on threads, the top of the tree with multithreaded BLAS.
  void factorize(const LowerCsc& a, int threads);
  // Factors supernode sn (its block of L holds A plus every descendant's update; LL^T, or LDL^T
  // when `indefinite`) and subtracts its update from its ancestors' blocks; locks[anc] guards a
  // shared ancestor.
  void factor_supernode(int64_t sn, cholesky_detail::FactorBuffers& buf, std::vector<std::mutex>* locks,
                        const std::vector<char>& shared);
  // Subtracts the update L_RJ R^T of supernode sn (L_RJ: its rows below the diagonal block; R:
  // r x nc, leading dimension ldr, R == L_RJ for the Cholesky, W = L_RJ D for the LDL^T) from
  // its ancestors' blocks, lower half only.
  void subtract_update(int64_t sn, const double* right, int64_t ldr, cholesky_detail::FactorBuffers& buf,
                       std::vector<std::mutex>* locks, const std::vector<char>& shared);
  // LDL^T step of supernode sn (cholesky_ldlt.cpp): dsytrf_rk on the diagonal block (throws
  // NotPositiveDefinite on a zero pivot), the in-block order, L_RJ = A_RJ P L_JJ^-T D^-1 in place
  // and W = L_RJ D in buf.scaled.
  void ldlt_supernode(int64_t sn, cholesky_detail::FactorBuffers& buf);
  // Negative eigenvalues of D after an LDL^T, or -1 when a pivot block is singular or not finite.
  int32_t ldlt_inertia() const;
  // x = A^-1 b with the LDL^T, one column: forward by supernodes, D^-1, backward (one thread).
  void ldlt_solve(const double* b, double* x) const;
  // The Cholesky's CHOLMOD solves `systems` (one or two) in turn on the column-major n x k block
  // b into x, with a workspace from the pool (returned to it after).
  void cholmod_solves(std::initializer_list<int> systems, const double* b, int32_t k, double* x) const;
  // Refuses a numerically singular matrix: rounding leaves the pivot of an unsupported mode tiny
  // but positive, so a pivot below 1e-12 x its diagonal entry counts as not positive.
  void check_pivots(const LowerCsc& a) const;
  // The Takahashi step of supernode sn: fills its block of Z (out, the layout of its block of L)
  // from L and the blocks of its ancestors (block[a] for every ancestor a).
  void selinv_supernode(int64_t sn, const double* const* block, double* out, cholesky_detail::SelInvBuffers& buf) const;
  // Z = (L L^T)^-1 on the pattern of L, supernode by supernode; take(sn, z_sn) is called once per
  // supernode (on any worker thread) while its block is alive, to copy out what the caller needs.
  void selected_inverse(int threads, const FractionProgress& progress,
                        const std::function<void(int64_t, const double*)>& take) const;
};

}  // namespace tw::fem
