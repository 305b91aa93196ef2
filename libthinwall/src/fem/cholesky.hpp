// Sparse Cholesky factorization of an SPD matrix: a symbolic analysis made once
// (cholesky_analysis.cpp: CHOLMOD's supernodal analysis with METIS ordering), our tree-parallel
// numeric factorization in CHOLMOD's layout, repeatable with new values on the same analysis
// (cholesky_numeric.cpp), multi-right-hand-side solves (cholesky_solve.cpp) and selected inversion
// on the factor (cholesky_selinv.cpp). On the same analysis and by the same tree-parallel code, a
// supernodal LDL^T of a symmetric indefinite matrix with its inertia (cholesky_ldlt.cpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "base/error.hpp"

namespace tw::fem {

// A symmetric matrix given by its lower triangle in compressed sparse columns (sorted rows).
struct LowerCsc {
  int32_t n = 0;
  std::vector<int64_t> colptr;  // n + 1
  std::vector<int32_t> rowind;  // row >= column within each column
  std::vector<double> values;
};

// TW_ERR_SINGULAR from the factorization, with the failing equation (original numbering), so a
// caller can name the vertex behind it.
class NotPositiveDefinite : public Error {
 public:
  NotPositiveDefinite(int32_t equation, const std::string& message)
      : Error(Status::singular, message), equation_(equation) {}
  int32_t equation() const noexcept { return equation_; }

 private:
  int32_t equation_;
};

// Progress of a long computation, fraction in [0, 1], called on the calling thread only; an
// exception it throws (e.g. cancellation) stops the computation and propagates.
using FractionProgress = std::function<void(double)>;

class SparseCholesky {
 public:
  // Analyzes and factors A. Every (i, j) of extra_pattern is added as a structural zero before
  // the symbolic analysis, so that entry of the inverse lies in the factor's pattern.
  // Throws NotPositiveDefinite (TW_ERR_SINGULAR) naming the failing equation.
  SparseCholesky(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra_pattern,
                 int threads);
  // Analyzes a's pattern like the constructor above but factors nothing: refactor or
  // refactor_indefinite must succeed before a solve.
  struct AnalysisOnly {};
  SparseCholesky(const LowerCsc& a, AnalysisOnly);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Factors new values on the analysed pattern without analysing again (a Newton step, a new
  // material): a must have exactly the colptr and rowind the analysis was made for (else
  // TW_ERR_INVALID_ARGUMENT). Throws NotPositiveDefinite like the constructor; after a failed
  // refactor, solves and inverse_entries throw until a refactor succeeds. Not to be called while
  // another thread solves with this factor.
  void refactor(const LowerCsc& a, int threads);

  // Factors new values of a symmetric, possibly indefinite matrix on the analysed pattern (same
  // check as refactor) as P A P^T = M D M^T: the supernodes of the analysis, each diagonal block
  // factored by LAPACK's dsytrf_rk (bounded Bunch-Kaufman pivoting inside the block, D with 1x1
  // and 2x2 blocks). Returns the number of negative eigenvalues of D, which is A's (Sylvester),
  // or -1 when A is singular to this factorization (a zero pivot of D or a non-finite one; then
  // solves throw until a factorization succeeds). Negative pivots are never an error. Solves then
  // use this factor; inverse_entries needs a Cholesky (refactor).
  int32_t refactor_indefinite(const LowerCsc& a, int threads);

  int32_t size() const;
  int64_t factor_nonzeros() const;
  // Flops of the numeric factorization and of the selected inversion, from the supernodes.
  double factor_flops() const;
  double inversion_flops() const;
  // Flops of computing entries (i, j) of A^-1 outside the pattern by sparse solves instead: one
  // forward solve of e_j to the root of the elimination tree and one backward solve pruned to
  // i's supernode per distinct (j, supernode of i), each supernode on those paths costing its
  // triangle and the product with its rows below (a measure for bench/pair_pattern_flops).
  double path_solve_flops(const std::vector<std::pair<int32_t, int32_t>>& entries) const;
  double symbolic_seconds() const;
  // True when the symbolic analysis and ordering came from a live factorization of the same
  // pattern (kept for reuse while any factorization of the pattern lives; nothing else is shared).
  bool reused_analysis() const;
  double numeric_seconds() const;

  // X = A^-1 B for column-major n x k blocks; safe to call from several threads at once.
  void solve(const double* b, int32_t k, double* x) const;
  // Y = L^-1 P B for the Cholesky P A P^T = L L^T (column-major n x k blocks), half a solve:
  // B_i^T A^-1 B_j = Y_i^T Y_j. Thread-safe like solve; TW_ERR_INTERNAL for an LDL^T factor.
  void forward_solve(const double* b, int32_t k, double* y) const;

  // True when entry (i, j) of A^-1 lies in the factor's pattern (inverse_entries can return it).
  bool in_pattern(int32_t i, int32_t j) const;

  // Entries (i, j) of A^-1 for the requested pairs; every pair must lie in the factor's pattern
  // (diagonal blocks of supernodes, or pairs given as extra_pattern), else TW_ERR_INVALID_ARGUMENT.
  // Supernodal selected inversion (Takahashi recurrences), independent subtrees on threads.
  std::vector<double> inverse_entries(const std::vector<std::pair<int32_t, int32_t>>& entries,
                                      int threads, const FractionProgress& progress = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tw::fem
