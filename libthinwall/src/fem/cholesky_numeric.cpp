// Numeric side of SparseCholesky (ours, in CHOLMOD's supernodal LL^T layout, so CHOLMOD solves
// with it): right-looking by supernodes. Each block of L starts as its part of A; a supernode,
// once every descendant has updated it, factors its diagonal block (potrf), forms L_RJ, and
// subtracts L_RJ L_RJ^T from its ancestors' blocks. Disjoint subtrees run on different threads (a
// lock per top supernode guards the blocks several of them update), then the top of the tree runs
// in order with multithreaded BLAS. CHOLMOD's own numeric factorization gained 1.15x from the
// second core here (its parallelism is only inside BLAS calls): 9.3 s against 6.0-7.0 s for this
// one on a 50k-vertex bottle. refactor() runs it again with new values on the same analysis;
// refactor_indefinite() runs the same loop with the LDL^T step of cholesky_ldlt.cpp.
#include "fem/cholesky_impl.hpp"

#include <cblas.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <string>

#include "base/parallel.hpp"

namespace tw::fem {
using cholesky_detail::Clock;
using cholesky_detail::seconds_since;
using cholesky_detail::throw_cholmod;
using cholesky_detail::FactorBuffers;
using cholesky_detail::UpdateRun;
using cholesky_detail::SupernodeTree;

void SparseCholesky::Impl::check_pivots(const LowerCsc& a) const {
  const Impl& m = *this;
  constexpr double kPivotRatio = 1e-12;
  const auto* perm = static_cast<const int64_t*>(m.factor->Perm);
  for (int64_t sn = 0; sn < m.nsuper(); ++sn) {
    const int64_t k1 = m.super()[sn], nr = m.pi()[sn + 1] - m.pi()[sn];
    const double* l = m.x() + m.px()[sn];
    for (int64_t k = k1; k < m.super()[sn + 1]; ++k) {
      const double lkk = l[(k - k1) * nr + (k - k1)];
      const int64_t equation = perm[k];
      const double diagonal = a.colptr[equation + 1] > a.colptr[equation] &&
                                      a.rowind[a.colptr[equation]] == equation
                                  ? a.values[a.colptr[equation]]
                                  : 0.0;
      if (!(lkk * lkk > kPivotRatio * diagonal))
        throw NotPositiveDefinite(static_cast<int32_t>(equation),
                                  "the matrix is singular to working precision: the pivot of equation " +
                                      std::to_string(equation) + " is " + std::to_string(lkk * lkk) +
                                      ", below 1e-12 x its diagonal entry " + std::to_string(diagonal));
    }
  }
}

void SparseCholesky::Impl::factor_values(const LowerCsc& a, int threads) {
  factored = false;
  indefinite = false;
  const auto start = Clock::now();
  factorize(a, resolve_threads(threads));
  numeric_seconds = seconds_since(start);
  check_pivots(a);
  factored = true;
}

void SparseCholesky::Impl::check_pattern(const LowerCsc& a) const {
  cholesky_detail::check_lower(a);
  if (a.n != n || a.colptr != pattern_colptr || a.rowind != pattern_rowind)
    throw Error(Status::invalid_argument, "SparseCholesky::refactor: the matrix does not have the analysed pattern (" +
                                             std::to_string(n) + " equations, " +
                                             std::to_string(pattern_rowind.size()) + " stored entries)");
}

void SparseCholesky::refactor(const LowerCsc& a, int threads) {
  impl_->check_pattern(a);
  impl_->factor_values(a, threads);
}

void SparseCholesky::Impl::factorize(const LowerCsc& a, int threads) {
  const int64_t ns = nsuper();
  const int nthreads = std::max(1, threads);
  double* lx = static_cast<double*>(factor->x);

  // A in elimination order, lower triangle by column (rows unsorted).
  std::vector<int64_t> colptr(n + 1, 0);
  for (int32_t j = 0; j < n; ++j)
    for (int64_t k = a.colptr[j]; k < a.colptr[j + 1]; ++k)
      ++colptr[std::min(inverse_perm[a.rowind[k]], inverse_perm[j]) + 1];
  for (int32_t j = 0; j < n; ++j) colptr[j + 1] += colptr[j];
  std::vector<int32_t> rowind(colptr[n]);
  std::vector<double> values(colptr[n]);
  {
    std::vector<int64_t> fill(colptr.begin(), colptr.end() - 1);
    for (int32_t j = 0; j < n; ++j)
      for (int64_t k = a.colptr[j]; k < a.colptr[j + 1]; ++k) {
        const int64_t p = inverse_perm[a.rowind[k]], q = inverse_perm[j];
        const int64_t at = fill[std::min(p, q)]++;
        rowind[at] = static_cast<int32_t>(std::max(p, q));
        values[at] = a.values[k];
      }
  }

  // Every block of L starts as the matching part of A (zero elsewhere); the threads take halves
  // of L, so its pages are also first touched on both cores.
  auto load_blocks = [&](int64_t from, int64_t to) {
    std::vector<int32_t> local(n);
    for (int64_t sn = from; sn < to; ++sn) {
      const int64_t k1 = super()[sn], k2 = super()[sn + 1], nr = pi()[sn + 1] - pi()[sn];
      double* l = lx + px()[sn];
      std::memset(l, 0, sizeof(double) * (k2 - k1) * nr);
      for (int64_t t = 0; t < nr; ++t) local[s()[pi()[sn] + t]] = static_cast<int32_t>(t);
      for (int64_t k = k1; k < k2; ++k)
        for (int64_t e = colptr[k]; e < colptr[k + 1]; ++e) l[(k - k1) * nr + local[rowind[e]]] += values[e];
    }
  };
  if (nthreads == 1) {
    load_blocks(0, ns);
  } else {
    int64_t half = 0;
    while (half < ns && px()[half] < px()[ns] / 2) ++half;
    run_on_threads(
        2, [&](bool on_caller, const std::atomic<bool>&) { on_caller ? load_blocks(0, half) : load_blocks(half, ns); },
        [] {});
  }

  const SupernodeTree tree = split_tree(threads, cholesky_detail::factor_step_flops);
  std::vector<char> shared(ns, 0);  // top supernodes: updated by several threads
  for (int64_t sn : tree.top) shared[sn] = 1;
  std::vector<std::mutex> locks(ns);
  {
    BlasThreads blas(1);
    std::atomic<size_t> next{0};
    run_on_threads(
        std::min<int>(nthreads, static_cast<int>(tree.subtrees.size())),
        [&](bool, const std::atomic<bool>& stop) {
          FactorBuffers buf;
          for (size_t t = next++; t < tree.subtrees.size() && !stop; t = next++) {
            const int64_t root = tree.subtrees[t];
            for (int64_t sn = tree.first[root]; sn <= root && !stop; ++sn) factor_supernode(sn, buf, &locks, shared);
          }
        },
        [] {});
  }
  BlasThreads blas(nthreads);
  FactorBuffers buf;
  for (auto it = tree.top.rbegin(); it != tree.top.rend(); ++it) factor_supernode(*it, buf, nullptr, shared);
  factor->minor = factor->n;
}

namespace cholesky_detail {

void solve_below(double* below, int64_t r, int64_t ldb, const double* diag, int64_t ldd, int64_t nc, bool unit,
                 std::vector<double>& inverse) {
  const int inc = static_cast<int>(nc), ir = static_cast<int>(r), ld = static_cast<int>(ldb);
  const CBLAS_DIAG kind = unit ? CblasUnit : CblasNonUnit;
  // Below wide blocks as a product with the inverse W = L^-1: OpenBLAS's trmm runs 2-3x faster
  // than its trsm at these shapes (measured at 2000 x 64 and 2000 x 256), and W costs a sixth of
  // the product or less.
  if (r >= 2 * nc) {
    inverse.resize(nc * nc);
    double* w = inverse.data();
    for (int64_t c = 0; c < nc; ++c) std::memcpy(w + c * nc + c, diag + c * ldd + c, sizeof(double) * (nc - c));
    int info = 0;
    dtrtri_("L", unit ? "U" : "N", &inc, w, &inc, &info, 1, 1);
    if (info != 0) throw Error(Status::internal, "factorization: singular diagonal block after a nonzero pivot");
    cblas_dtrmm(CblasColMajor, CblasRight, CblasLower, CblasTrans, kind, ir, inc, 1.0, w, inc, below, ld);
  } else {
    cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, kind, ir, inc, 1.0, diag, static_cast<int>(ldd),
                below, ld);
  }
}

}  // namespace cholesky_detail

void SparseCholesky::Impl::factor_supernode(int64_t sn, FactorBuffers& buf, std::vector<std::mutex>* locks,
                                            const std::vector<char>& shared) {
  const int64_t k1 = super()[sn], k2 = super()[sn + 1];
  const int64_t nc = k2 - k1, nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
  double* l = static_cast<double*>(factor->x) + px()[sn];
  if (indefinite) {
    ldlt_supernode(sn, buf);
    if (r > 0) subtract_update(sn, buf.scaled.data(), r, buf, locks, shared);
    return;
  }
  const int inc = static_cast<int>(nc), ldl = static_cast<int>(nr);
  int info = 0;
  dpotrf_("L", &inc, l, &ldl, &info, 1);
  if (info != 0) {
    const int64_t step = k1 + info - 1;
    const int32_t equation = static_cast<int32_t>(static_cast<const int64_t*>(factor->Perm)[step]);
    throw NotPositiveDefinite(equation, "the matrix is not positive definite: the pivot of equation " +
                                            std::to_string(equation) + " (step " + std::to_string(step) + " of " +
                                            std::to_string(n) + " in elimination order) is not positive");
  }
  if (r == 0) return;
  cholesky_detail::solve_below(l + nc, r, nr, l, nr, nc, false, buf.inverse);  // L_RJ = A_RJ L_JJ^-T
  subtract_update(sn, l + nc, nr, buf, locks, shared);
}

void SparseCholesky::Impl::subtract_update(int64_t sn, const double* right, int64_t ldr, FactorBuffers& buf,
                                           std::vector<std::mutex>* locks, const std::vector<char>& shared) {
  const int64_t nc = super()[sn + 1] - super()[sn], nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
  const double* below = static_cast<const double*>(factor->x) + px()[sn] + nc;
  const int inc = static_cast<int>(nc), ldl = static_cast<int>(nr);
  // The update goes to the ancestors by runs of rows (a run: the rows that are one ancestor's
  // columns; a column of the update lands in that ancestor's block). First the place of every row
  // in each run's ancestor, then the update in panels of columns across the runs (the Cholesky:
  // syrk on the panel's square, gemm below; the LDL^T: one gemm, its square in full; large
  // products even where runs are short), each subtracted at once.
  const int64_t* rows = s() + pi()[sn] + nc;
  buf.runs.clear();
  buf.pos.clear();
  buf.ends.clear();
  for (int64_t a = 0; a < r;) {
    const int64_t anc = super_of[rows[a]], offset = static_cast<int64_t>(buf.pos.size()) - a;
    buf.pos.resize(buf.pos.size() + (r - a));
    buf.ends.resize(buf.pos.size());
    const int64_t a1 = ancestor_positions(rows, a, r, anc, buf.pos.data() + offset, buf.ends.data() + offset);
    buf.runs.push_back({a, a1, anc, offset});
    a = a1;
  }
  constexpr int64_t kPanel = 256;
  size_t run = 0;
  for (int64_t c0 = 0; c0 < r; c0 += kPanel) {
    const int64_t w = std::min(kPanel, r - c0), h = r - c0;
    buf.update.resize(w * h);
    double* u = buf.update.data();
    if (right == below) {
      cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, static_cast<int>(w), inc, 1.0, below + c0, ldl, 0.0, u,
                  static_cast<int>(h));
      if (h > w)
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, static_cast<int>(h - w), static_cast<int>(w), inc, 1.0,
                    below + c0 + w, ldl, below + c0, ldl, 0.0, u + w, static_cast<int>(h));
    } else {
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, static_cast<int>(h), static_cast<int>(w), inc, 1.0,
                  below + c0, ldl, right + c0, static_cast<int>(ldr), 0.0, u, static_cast<int>(h));
    }
    for (int64_t c = c0; c < c0 + w;) {
      while (buf.runs[run].end <= c) ++run;
      const UpdateRun& k = buf.runs[run];
      const int64_t anr = pi()[k.ancestor + 1] - pi()[k.ancestor], stop = std::min(k.end, c0 + w);
      const int64_t* pos = buf.pos.data() + k.offset;  // pos[b], ends[b] for b >= k.begin
      const int64_t* ends = buf.ends.data() + k.offset;
      double* target = static_cast<double*>(factor->x) + px()[k.ancestor];
      std::unique_lock<std::mutex> lock;
      if (locks && shared[k.ancestor]) lock = std::unique_lock<std::mutex>((*locks)[k.ancestor]);
      for (; c < stop; ++c) {
        double* column = target + (rows[c] - super()[k.ancestor]) * anr;
        const double* uc = u + (c - c0) * h - c0;  // uc[b] = update (rows[b], rows[c])
        for (int64_t b = c; b < r; b = ends[b]) {
          double* __restrict t = column + pos[b];
          const double* __restrict v = uc + b;
          for (int64_t e = 0, len = ends[b] - b; e < len; ++e) t[e] -= v[e];
        }
      }
    }
  }
}

}  // namespace tw::fem
