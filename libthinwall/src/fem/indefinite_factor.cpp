// Supernodal Cholesky while positive definite, CHOLMOD simplicial LDL^T with inertia otherwise;
// see indefinite_factor.hpp.
#include "fem/indefinite_factor.hpp"

#include <cholmod.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "fem/cholesky_impl.hpp"

namespace tw::fem {

struct IndefiniteFactor::Impl {
  int threads = 0;
  int32_t n = 0;
  size_t entries = 0;
  std::unique_ptr<SparseCholesky> cholesky;
  bool try_cholesky = true;   // the next matrix goes to the Cholesky first
  bool cholesky_holds = false;  // the last successful factorization is the Cholesky's
  int count = 0;  // numeric factorizations
  int32_t negative = 0;
  // The LDL^T, analysed on first use.
  bool ldlt_started = false;
  cholmod_common common;
  cholmod_factor* ldlt = nullptr;
  std::vector<int64_t> colptr, rowind;
  std::vector<double> values;

  cholmod_sparse view() {
    return cholesky_detail::lower_view(n, values.size(), colptr.data(), rowind.data(), values.data());
  }
  bool factor_cholesky(const LowerCsc& a);
  bool factor_ldlt(const LowerCsc& a);
};

IndefiniteFactor::IndefiniteFactor(int threads) : impl_(std::make_unique<Impl>()) { impl_->threads = threads; }

IndefiniteFactor::~IndefiniteFactor() {
  if (!impl_->ldlt_started) return;
  cholmod_l_free_factor(&impl_->ldlt, &impl_->common);
  cholmod_l_finish(&impl_->common);
}

// The supernodal Cholesky of a; false when a is not positive definite.
bool IndefiniteFactor::Impl::factor_cholesky(const LowerCsc& a) {
  ++count;
  try {
    if (cholesky)
      cholesky->refactor(a, threads);
    else
      cholesky = std::make_unique<SparseCholesky>(a, std::vector<std::pair<int32_t, int32_t>>{}, threads);
    return true;
  } catch (const NotPositiveDefinite&) {
    return false;
  }
}

// The simplicial LDL^T of a and its negative pivots; false when a pivot is zero or not finite.
bool IndefiniteFactor::Impl::factor_ldlt(const LowerCsc& a) {
  if (!ldlt_started) {
    cholmod_l_start(&common);
    ldlt_started = true;
    common.print = 0;
    common.error_handler = nullptr;
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = 0;
    common.quick_return_if_not_posdef = 0;
    colptr.assign(a.colptr.begin(), a.colptr.end());
    rowind.assign(a.rowind.begin(), a.rowind.end());
    values.assign(a.values.begin(), a.values.end());
    cholmod_sparse pattern = view();
    ldlt = cholmod_l_analyze(&pattern, &common);
    if (!ldlt)
      throw Error(Status::internal, "indefinite factor: CHOLMOD analysis failed (status " +
                                       std::to_string(common.status) + ")");
  }
  std::memcpy(values.data(), a.values.data(), values.size() * sizeof(double));
  cholmod_sparse matrix = view();
  common.status = CHOLMOD_OK;
  ++count;
  const int ok = cholmod_l_factorize(&matrix, ldlt, &common);
  if (!ok || common.status != CHOLMOD_OK || ldlt->minor < ldlt->n) return false;
  // Simplicial LDL^T: the first entry of each column of L holds D_jj.
  const auto* lp = static_cast<const int64_t*>(ldlt->p);
  const auto* lx = static_cast<const double*>(ldlt->x);
  int32_t count = 0;
  for (int32_t j = 0; j < n; ++j) {
    const double d = lx[lp[j]];
    if (!std::isfinite(d) || d == 0) return false;
    count += d < 0;
  }
  negative = count;
  return true;
}

bool IndefiniteFactor::factorize(const LowerCsc& a) {
  Impl& m = *impl_;
  if (m.entries == 0) {
    m.n = a.n;
    m.entries = a.rowind.size();
  }
  if (a.n != m.n || a.rowind.size() != m.entries || a.values.size() != m.entries)
    throw Error(Status::internal, "indefinite factor: the matrix does not have the pattern of the first one");
  m.cholesky_holds = false;
  for (double v : a.values)
    if (!std::isfinite(v)) return false;
  if (m.try_cholesky && m.factor_cholesky(a)) {
    m.cholesky_holds = true;
    m.negative = 0;
    return true;
  }
  if (!m.factor_ldlt(a)) return false;
  m.try_cholesky = m.negative == 0;
  return true;
}

int32_t IndefiniteFactor::negative_pivots() const { return impl_->negative; }

int IndefiniteFactor::factorizations() const { return impl_->count; }

void IndefiniteFactor::solve(const double* b, double* x) const {
  Impl& m = *impl_;
  if (m.cholesky_holds) {
    // One right-hand side: triangular solves by supernode, too small to share between threads.
    BlasThreads blas(1);
    m.cholesky->solve(b, 1, x);
    return;
  }
  if (!m.ldlt_started) throw Error(Status::internal, "indefinite factor: solve before a successful factorization");
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(m.n);
  rhs.ncol = 1;
  rhs.nzmax = rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b);
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* out = cholmod_l_solve(CHOLMOD_A, m.ldlt, &rhs, &m.common);
  if (!out) throw Error(Status::internal, "indefinite factor: CHOLMOD solve failed");
  std::memcpy(x, out->x, sizeof(double) * m.n);
  cholmod_l_free_dense(&out, &m.common);
}

}  // namespace tw::fem
