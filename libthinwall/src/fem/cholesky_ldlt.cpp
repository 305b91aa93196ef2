// The supernodal LDL^T of SparseCholesky (refactor_indefinite): the Cholesky's analysis, layout
// and tree-parallel right-looking loop (cholesky_numeric.cpp), with another step per supernode.
// Its diagonal block, A_JJ after every descendant's update, is factored by LAPACK's dsytrf_rk,
// P^T A_JJ P = L_JJ D_J L_JJ^T (bounded Bunch-Kaufman pivoting inside the block, D_J with 1x1
// and 2x2 blocks). The rows below a supernode share one structure, so the in-block permutation
// only reorders its columns: W = A_RJ P L_JJ^-T, L_RJ = W D_J^-1 (stored), and the update
// L_RJ W^T goes to the ancestors as the Cholesky's does. The whole factor is A = M D M^T with M
// unit triangular up to the in-block permutations, so D has A's inertia (Sylvester). A zero pivot
// (no pivot can be delayed past its supernode) makes the matrix singular to this factorization.
#include <cblas.h>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "base/parallel.hpp"
#include "fem/cholesky_impl.hpp"

namespace tw::fem {
using cholesky_detail::Clock;
using cholesky_detail::FactorBuffers;
using cholesky_detail::seconds_since;

namespace {

// (u, v) = B^-1 (u, v) for the 2x2 pivot block B = [a e; e c] of D.
inline void solve_pivot_block(double a, double e, double c, double& u, double& v) {
  const double det = a * c - e * e, u0 = u;
  u = (c * u0 - e * v) / det;
  v = (a * v - e * u0) / det;
}

}  // namespace

int32_t SparseCholesky::refactor_indefinite(const LowerCsc& a, int threads) {
  Impl& m = *impl_;
  m.check_pattern(a);
  m.factored = false;
  m.indefinite = true;
  m.block_order.resize(m.n);
  m.d_subdiagonal.resize(m.n);
  const auto start = Clock::now();
  try {
    m.factorize(a, resolve_threads(threads));
  } catch (const NotPositiveDefinite&) {
    return -1;  // a zero pivot
  }
  m.numeric_seconds = seconds_since(start);
  const int32_t negative = m.ldlt_inertia();
  m.factored = negative >= 0;
  return negative;
}

void SparseCholesky::Impl::ldlt_supernode(int64_t sn, FactorBuffers& buf) {
  const int64_t k1 = super()[sn], k2 = super()[sn + 1];
  const int64_t nc = k2 - k1, nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
  double* l = static_cast<double*>(factor->x) + px()[sn];
  const int inc = static_cast<int>(nc), ldl = static_cast<int>(nr);
  buf.pivots.resize(nc);
  buf.subdiagonal.resize(nc);
  int info = 0, query = -1;
  double size = 0;
  dsytrf_rk_("L", &inc, l, &ldl, buf.subdiagonal.data(), buf.pivots.data(), &size, &query, &info, 1);
  const int lwork = std::max(1, static_cast<int>(size));
  buf.work.resize(lwork);
  dsytrf_rk_("L", &inc, l, &ldl, buf.subdiagonal.data(), buf.pivots.data(), buf.work.data(), &lwork, &info, 1);
  if (info < 0) throw Error(Status::internal, "LDL^T: dsytrf_rk refused argument " + std::to_string(-info));
  if (info > 0) {
    const int32_t equation = static_cast<int32_t>(static_cast<const int64_t*>(factor->Perm)[k1 + info - 1]);
    throw NotPositiveDefinite(equation, "the matrix is singular: a zero pivot at equation " + std::to_string(equation));
  }
  // The interchanges, applied in turn, give the order of the block's columns.
  int32_t* order = block_order.data() + k1;
  for (int64_t i = 0; i < nc; ++i) order[i] = static_cast<int32_t>(i);
  for (int64_t i = 0; i < nc; ++i) std::swap(order[i], order[std::abs(buf.pivots[i]) - 1]);
  std::memcpy(d_subdiagonal.data() + k1, buf.subdiagonal.data(), sizeof(double) * nc);
  if (r == 0) return;

  double* below = l + nc;
  buf.scaled.resize(r * nc);
  double* w = buf.scaled.data();
  for (int64_t i = 0; i < nc; ++i) std::memcpy(w + i * r, below + order[i] * nr, sizeof(double) * r);
  cholesky_detail::solve_below(w, r, r, l, nr, nc, true, buf.inverse);  // W = A_RJ P L_JJ^-T
  for (int64_t i = 0; i < nc; ++i) {  // L_RJ = W D^-1
    const double a = l[i * nr + i], e = buf.subdiagonal[i];
    double* out = below + i * nr;
    const double* wi = w + i * r;
    if (e == 0) {
      for (int64_t t = 0; t < r; ++t) out[t] = wi[t] / a;
      continue;
    }
    const double c = l[(i + 1) * nr + i + 1];
    double* out2 = out + nr;
    const double* wi2 = wi + r;
    for (int64_t t = 0; t < r; ++t) {
      out[t] = wi[t];
      out2[t] = wi2[t];
      solve_pivot_block(a, e, c, out[t], out2[t]);
    }
    ++i;
  }
}

int32_t SparseCholesky::Impl::ldlt_inertia() const {
  const double* lx = x();
  for (int64_t p = 0, end = px()[nsuper()]; p < end; ++p)
    if (!std::isfinite(lx[p])) return -1;
  int32_t negative = 0;
  for (int64_t sn = 0; sn < nsuper(); ++sn) {
    const int64_t k1 = super()[sn], nc = super()[sn + 1] - k1, nr = pi()[sn + 1] - pi()[sn];
    const double* l = lx + px()[sn];
    for (int64_t i = 0; i < nc; ++i) {
      const double a = l[i * nr + i], e = d_subdiagonal[k1 + i];
      if (e == 0) {
        if (a == 0) return -1;
        negative += a < 0;
        continue;
      }
      const double c = l[(i + 1) * nr + i + 1], det = a * c - e * e;
      if (det == 0 || !std::isfinite(det)) return -1;
      negative += det < 0 ? 1 : (a < 0 ? 2 : 0);  // det > 0: both eigenvalues of a's sign
      ++i;
    }
  }
  return negative;
}

void SparseCholesky::Impl::ldlt_solve(const double* b, double* out) const {
  const auto* perm = static_cast<const int64_t*>(factor->Perm);
  std::vector<double> y(n), local, gathered;
  for (int64_t k = 0; k < n; ++k) y[k] = b[perm[k]];
  // Forward, M y = P b: by supernodes, the in-block order, L_JJ, then L_RJ into the rows below.
  for (int64_t sn = 0; sn < nsuper(); ++sn) {
    const int64_t k1 = super()[sn], nc = super()[sn + 1] - k1, nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
    const double* l = x() + px()[sn];
    local.resize(nc);
    for (int64_t i = 0; i < nc; ++i) local[i] = y[k1 + block_order[k1 + i]];
    cblas_dtrsv(CblasColMajor, CblasLower, CblasNoTrans, CblasUnit, static_cast<int>(nc), l, static_cast<int>(nr),
                local.data(), 1);
    std::memcpy(y.data() + k1, local.data(), sizeof(double) * nc);  // in the block's pivoted order
    if (r == 0) continue;
    gathered.resize(r);
    cblas_dgemv(CblasColMajor, CblasNoTrans, static_cast<int>(r), static_cast<int>(nc), 1.0, l + nc,
                static_cast<int>(nr), local.data(), 1, 0.0, gathered.data(), 1);
    const int64_t* rows = s() + pi()[sn] + nc;
    for (int64_t t = 0; t < r; ++t) y[rows[t]] -= gathered[t];
  }
  // Backward, D M^T x = y: by supernodes from the root, D_J^-1, L_RJ^T from the rows below
  // (final already), L_JJ^-T, back to the block's own order.
  for (int64_t sn = nsuper() - 1; sn >= 0; --sn) {
    const int64_t k1 = super()[sn], nc = super()[sn + 1] - k1, nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
    const double* l = x() + px()[sn];
    local.assign(y.begin() + k1, y.begin() + k1 + nc);
    for (int64_t i = 0; i < nc; ++i) {
      const double a = l[i * nr + i], e = d_subdiagonal[k1 + i];
      if (e == 0) {
        local[i] /= a;
        continue;
      }
      solve_pivot_block(a, e, l[(i + 1) * nr + i + 1], local[i], local[i + 1]);
      ++i;
    }
    if (r > 0) {
      const int64_t* rows = s() + pi()[sn] + nc;
      gathered.resize(r);
      for (int64_t t = 0; t < r; ++t) gathered[t] = y[rows[t]];
      cblas_dgemv(CblasColMajor, CblasTrans, static_cast<int>(r), static_cast<int>(nc), -1.0, l + nc,
                  static_cast<int>(nr), gathered.data(), 1, 1.0, local.data(), 1);
    }
    cblas_dtrsv(CblasColMajor, CblasLower, CblasTrans, CblasUnit, static_cast<int>(nc), l, static_cast<int>(nr),
                local.data(), 1);
    for (int64_t i = 0; i < nc; ++i) y[k1 + block_order[k1 + i]] = local[i];
  }
  for (int64_t k = 0; k < n; ++k) out[perm[k]] = y[k];
}

}  // namespace tw::fem
