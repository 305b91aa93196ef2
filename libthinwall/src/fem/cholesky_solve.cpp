// Solves with SparseCholesky's factor: the Cholesky by CHOLMOD's supernodal solve,
// multi-right-hand-side, thread-safe through a pool of per-call CHOLMOD workspaces; the LDL^T by
// our supernodal solve column by column (cholesky_ldlt.cpp).
#include "fem/cholesky_impl.hpp"

#include <cstring>
#include <string>

namespace tw::fem {
using cholesky_detail::throw_cholmod;

void SparseCholesky::Impl::cholmod_solves(std::initializer_list<int> systems, const double* b, int32_t k,
                                          double* x) const {
  std::unique_ptr<cholesky_detail::SolveWorkspace> ws;
  {
    std::lock_guard<std::mutex> lock(pool_mutex);
    if (!pool.empty()) {
      ws = std::move(pool.back());
      pool.pop_back();
    }
  }
  if (!ws) ws = std::make_unique<cholesky_detail::SolveWorkspace>();
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(n);
  rhs.ncol = static_cast<size_t>(k);
  rhs.nzmax = rhs.nrow * rhs.ncol;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b);  // read only
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  // Each system but the last writes the workspace's stage, which the next one reads (at most two).
  cholmod_dense* in = &rhs;
  size_t left = systems.size();
  for (int system : systems) {
    cholmod_dense** out = --left == 0 ? &ws->x : &ws->stage;
    if (!cholmod_l_solve2(system, factor, in, nullptr, out, nullptr, &ws->y, &ws->e, &ws->common))
      throw_cholmod(ws->common, "solve");
    in = *out;
  }
  std::memcpy(x, ws->x->x, sizeof(double) * rhs.nzmax);
  std::lock_guard<std::mutex> lock(pool_mutex);
  pool.push_back(std::move(ws));
}

void SparseCholesky::solve(const double* b, int32_t k, double* x) const {
  if (k <= 0) return;
  const Impl& m = *impl_;
  m.require_factor("solve");
  if (m.indefinite) {
    for (int32_t j = 0; j < k; ++j) m.ldlt_solve(b + static_cast<int64_t>(j) * m.n, x + static_cast<int64_t>(j) * m.n);
    return;
  }
  m.cholmod_solves({CHOLMOD_A}, b, k, x);
}

void SparseCholesky::forward_solve(const double* b, int32_t k, double* y) const {
  if (k <= 0) return;
  const Impl& m = *impl_;
  m.require_factor("forward_solve");
  if (m.indefinite)
    throw Error(Status::internal, "forward_solve: the factor is an LDL^T (refactor_indefinite), not a Cholesky");
  m.cholmod_solves({CHOLMOD_P, CHOLMOD_L}, b, k, y);
}

}  // namespace tw::fem
