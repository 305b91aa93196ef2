// LDL^T factorization of a symmetric, possibly indefinite matrix (CHOLMOD simplicial LDL^T) with
// its inertia: the number of negative pivots, which counts the negative eigenvalues (Sylvester).
// One symbolic analysis serves every matrix of the same pattern (the tangents of a path).
#pragma once
#include <cstdint>
#include <memory>

#include "fem/cholesky.hpp"

namespace tw::fem {

class IndefiniteFactor {
 public:
  // Analyzes the pattern of a (its values are not used).
  explicit IndefiniteFactor(const LowerCsc& pattern);
  ~IndefiniteFactor();

  // Factors a matrix of the analyzed pattern. Returns false (never throws) when a pivot is zero
  // or not finite: the matrix is singular there. Negative pivots are fine.
  bool factorize(const LowerCsc& a);
  // Negative pivots of the last successful factorization.
  int32_t negative_pivots() const;
  // x = A^-1 b for one right-hand side of length n.
  void solve(const double* b, double* x) const;
  int32_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tw::fem
