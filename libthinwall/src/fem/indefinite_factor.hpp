// The factor of a symmetric, possibly indefinite matrix (a tangent along a path) with its
// inertia: the number of negative pivots, which counts the negative eigenvalues (Sylvester).
// One symbolic analysis for the pattern (fem/cholesky.hpp, made on the first matrix) serves two
// numeric factorizations: while the matrix is positive definite (0 negative pivots) the
// supernodal Cholesky; where that Cholesky fails (not positive definite, or a pivot below 1e-12
// of its diagonal entry) the supernodal LDL^T on the same supernodes (SparseCholesky::
// refactor_indefinite: Bunch-Kaufman pivoting inside each diagonal block), which gives the count
// and costs about 1.2 Choleskys. After an indefinite matrix the next one goes to the LDL^T first
// (back to the Cholesky once the count is 0 again), so a path past a limit point does not pay a
// failed Cholesky on every tangent. Solves are supernodal with either factor.
#pragma once
#include <cstdint>
#include <memory>

#include "fem/cholesky.hpp"

namespace tw::fem {

class IndefiniteFactor {
 public:
  // A factor for matrices of one pattern (given by the first factorize), on `threads` threads.
  explicit IndefiniteFactor(int threads);
  ~IndefiniteFactor();
  IndefiniteFactor(const IndefiniteFactor&) = delete;
  IndefiniteFactor& operator=(const IndefiniteFactor&) = delete;

  // Factors a matrix (every call the same pattern). Returns false (never throws) when it is
  // singular: a zero or non-finite pivot, or a non-finite entry. Negative pivots are fine.
  bool factorize(const LowerCsc& a);
  // Negative pivots of the last successful factorization.
  int32_t negative_pivots() const;
  // Numeric factorizations so far: every Cholesky tried (a failed one included) and LDL^T.
  int factorizations() const;
  // x = A^-1 b for one right-hand side of length n (after a successful factorize).
  void solve(const double* b, double* x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tw::fem
