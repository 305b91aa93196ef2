// CHOLMOD simplicial LDL^T with inertia; see indefinite_factor.hpp.
#include "fem/indefinite_factor.hpp"

#include <cholmod.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "base/error.hpp"
#include "fem/cholesky_impl.hpp"

namespace tw::fem {

struct IndefiniteFactor::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  std::vector<int64_t> colptr, rowind;
  std::vector<double> values;
  int32_t n = 0;
  int32_t negative = 0;
  cholmod_sparse view() {
    return cholesky_detail::lower_view(n, values.size(), colptr.data(), rowind.data(), values.data());
  }
};

IndefiniteFactor::IndefiniteFactor(const LowerCsc& pattern) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  cholmod_l_start(&m.common);
  m.common.print = 0;
  m.common.error_handler = nullptr;
  m.common.supernodal = CHOLMOD_SIMPLICIAL;
  m.common.final_ll = 0;
  m.common.quick_return_if_not_posdef = 0;
  m.n = pattern.n;
  m.colptr.assign(pattern.colptr.begin(), pattern.colptr.end());
  m.rowind.assign(pattern.rowind.begin(), pattern.rowind.end());
  m.values.assign(pattern.rowind.size(), 0.0);
  for (int32_t j = 0; j < m.n; ++j) m.values[m.colptr[j]] = 1.0;  // the diagonal comes first in each column
  cholmod_sparse a = m.view();
  m.factor = cholmod_l_analyze(&a, &m.common);
  if (!m.factor) {
    cholmod_l_finish(&m.common);
    throw Error(Status::internal, "indefinite factor: CHOLMOD analysis failed (status " +
                                     std::to_string(m.common.status) + ")");
  }
}

IndefiniteFactor::~IndefiniteFactor() {
  cholmod_l_free_factor(&impl_->factor, &impl_->common);
  cholmod_l_finish(&impl_->common);
}

bool IndefiniteFactor::factorize(const LowerCsc& a) {
  Impl& m = *impl_;
  if (a.n != m.n || a.rowind.size() != m.values.size())
    throw Error(Status::internal, "indefinite factor: the matrix does not have the analyzed pattern");
  std::memcpy(m.values.data(), a.values.data(), m.values.size() * sizeof(double));
  cholmod_sparse view = m.view();
  m.common.status = CHOLMOD_OK;
  const int ok = cholmod_l_factorize(&view, m.factor, &m.common);
  if (!ok || m.common.status != CHOLMOD_OK || m.factor->minor < m.factor->n) return false;
  // Simplicial LDL^T: the first entry of each column of L holds D_jj.
  const auto* lp = static_cast<const int64_t*>(m.factor->p);
  const auto* lx = static_cast<const double*>(m.factor->x);
  int32_t negative = 0;
  for (int32_t j = 0; j < m.n; ++j) {
    const double d = lx[lp[j]];
    if (!std::isfinite(d) || d == 0) return false;
    negative += d < 0;
  }
  m.negative = negative;
  return true;
}

int32_t IndefiniteFactor::negative_pivots() const { return impl_->negative; }

int32_t IndefiniteFactor::size() const { return impl_->n; }

void IndefiniteFactor::solve(const double* b, double* x) const {
  Impl& m = *impl_;
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(m.n);
  rhs.ncol = 1;
  rhs.nzmax = rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b);
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* out = cholmod_l_solve(CHOLMOD_A, m.factor, &rhs, &m.common);
  if (!out) throw Error(Status::internal, "indefinite factor: CHOLMOD solve failed");
  std::memcpy(x, out->x, sizeof(double) * m.n);
  cholmod_l_free_dense(&out, &m.common);
}

}  // namespace tw::fem
