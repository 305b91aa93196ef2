// Solves with SparseCholesky's factor: the Cholesky by CHOLMOD's supernodal solve,
// multi-right-hand-side, thread-safe through a pool of per-call CHOLMOD workspaces; the LDL^T by
// our supernodal solve column by column (cholesky_ldlt.cpp).
#include "fem/cholesky_impl.hpp"

#include <cstring>

namespace tw::fem {
using cholesky_detail::throw_cholmod;

void SparseCholesky::solve(const double* b, int32_t k, double* x) const {
  if (k <= 0) return;
  const Impl& m = *impl_;
  m.require_factor("solve");
  if (m.indefinite) {
    for (int32_t j = 0; j < k; ++j) m.ldlt_solve(b + static_cast<int64_t>(j) * m.n, x + static_cast<int64_t>(j) * m.n);
    return;
  }
  std::unique_ptr<cholesky_detail::SolveWorkspace> ws;
  {
    std::lock_guard<std::mutex> lock(m.pool_mutex);
    if (!m.pool.empty()) {
      ws = std::move(m.pool.back());
      m.pool.pop_back();
    }
  }
  if (!ws) ws = std::make_unique<cholesky_detail::SolveWorkspace>();

  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(m.n);
  rhs.ncol = static_cast<size_t>(k);
  rhs.nzmax = rhs.nrow * rhs.ncol;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b);  // read only
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_l_solve2(CHOLMOD_A, m.factor, &rhs, nullptr, &ws->x, nullptr, &ws->y, &ws->e, &ws->common))
    throw_cholmod(ws->common, "solve");
  std::memcpy(x, ws->x->x, sizeof(double) * rhs.nzmax);

  std::lock_guard<std::mutex> lock(m.pool_mutex);
  m.pool.push_back(std::move(ws));
}

}  // namespace tw::fem
