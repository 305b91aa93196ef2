// Supernodal Cholesky while positive definite, the supernodal LDL^T on the same analysis with
// inertia otherwise; see indefinite_factor.hpp.
#include "fem/indefinite_factor.hpp"

#include <cmath>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::fem {

struct IndefiniteFactor::Impl {
  int threads = 0;
  int32_t n = 0;
  size_t entries = 0;
  std::unique_ptr<SparseCholesky> factor;  // analysed on the first matrix
  bool try_cholesky = true;  // the next matrix goes to the Cholesky first
  bool factored = false;     // the last factorization succeeded
  int count = 0;             // numeric factorizations
  int32_t negative = 0;
};

IndefiniteFactor::IndefiniteFactor(int threads) : impl_(std::make_unique<Impl>()) { impl_->threads = threads; }

IndefiniteFactor::~IndefiniteFactor() = default;

bool IndefiniteFactor::factorize(const LowerCsc& a) {
  Impl& m = *impl_;
  if (m.entries == 0) {
    m.n = a.n;
    m.entries = a.rowind.size();
  }
  if (a.n != m.n || a.rowind.size() != m.entries || a.values.size() != m.entries)
    throw Error(Status::internal, "indefinite factor: the matrix does not have the pattern of the first one");
  m.factored = false;
  for (double v : a.values)
    if (!std::isfinite(v)) return false;
  if (!m.factor) m.factor = std::make_unique<SparseCholesky>(a, SparseCholesky::AnalysisOnly{});
  if (m.try_cholesky) {
    ++m.count;
    try {
      m.factor->refactor(a, m.threads);
      m.negative = 0;
      m.factored = true;
      return true;
    } catch (const NotPositiveDefinite&) {
      // not positive definite (or nearly singular): the LDL^T decides
    }
  }
  ++m.count;
  const int32_t negative = m.factor->refactor_indefinite(a, m.threads);
  if (negative < 0) return false;
  m.negative = negative;
  m.try_cholesky = negative == 0;
  m.factored = true;
  return true;
}

int32_t IndefiniteFactor::negative_pivots() const { return impl_->negative; }

int IndefiniteFactor::factorizations() const { return impl_->count; }

void IndefiniteFactor::solve(const double* b, double* x) const {
  const Impl& m = *impl_;
  if (!m.factored) throw Error(Status::internal, "indefinite factor: solve before a successful factorization");
  // One right-hand side: triangular solves by supernode, too small to share between threads.
  BlasThreads blas(1);
  m.factor->solve(b, 1, x);
}

}  // namespace tw::fem
