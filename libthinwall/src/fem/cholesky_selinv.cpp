// Selected inversion on SparseCholesky's factor (Takahashi recurrences): with P A P^T = L L^T and
// Z = (L L^T)^-1, for each supernode J (columns J, rows R below its diagonal block), from the last
// supernode to the first:
//   Y    = L_RJ L_JJ^-1
//   Z_RJ = -Z_RR Y                        (Z_RR gathered from ancestors: the fill property puts
//   Z_JJ = L_JJ^-T L_JJ^-1 - Y^T Z_RJ      every (R, R) pair inside their part of the pattern)
// Each supernode's block of Z has the layout of its block of L. A supernode only reads its
// ancestors, so disjoint subtrees of the supernodal elimination tree run on different threads;
// the top of the tree (few, large supernodes) runs with multithreaded BLAS instead. Below the
// top, a block lives on its thread's stack only until its subtree is done (the requested entries
// are copied out first): the live blocks are one root path, a fraction of the whole Z, and the
// stack's memory is reused from subtree to subtree instead of faulting in fresh pages.
#include "fem/cholesky_impl.hpp"

#include <cblas.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <string>

#include "base/parallel.hpp"

namespace tw::fem {
using cholesky_detail::Clock;
using cholesky_detail::SelInvBuffers;
using cholesky_detail::seconds_since;
using cholesky_detail::SupernodeTree;

void SparseCholesky::Impl::selinv_supernode(int64_t sn, const double* const* block, double* zs,
                                            SelInvBuffers& buf) const {
  const Impl& m = *this;
  const int64_t k1 = m.super()[sn], k2 = m.super()[sn + 1];
  const int64_t nc = k2 - k1, nr = m.pi()[sn + 1] - m.pi()[sn], r = nr - nc;
  const double* l = m.x() + m.px()[sn];
  const int64_t* rows = m.s() + m.pi()[sn] + nc;  // the r rows below the diagonal block
  const int inc = static_cast<int>(nc);
  int info = 0;

  // W = L_JJ^-1 (lower triangle).
  buf.inv_diag.resize(nc * nc);
  double* w = buf.inv_diag.data();
  for (int64_t c = 0; c < nc; ++c) std::memcpy(w + c * nc + c, l + c * nr + c, sizeof(double) * (nc - c));
  dtrtri_("L", "N", &inc, w, &inc, &info, 1, 1);
  if (info != 0) throw Error(Status::internal, "selected inversion: singular diagonal block of the factor");

  if (r > 0) {
    // Y = L_RJ L_JJ^-1 = L_RJ W.
    buf.y.resize(r * nc);
    double* y = buf.y.data();
    for (int64_t c = 0; c < nc; ++c) std::memcpy(y + c * r, l + c * nr + nc, sizeof(double) * r);
    cblas_dtrmm(CblasColMajor, CblasRight, CblasLower, CblasNoTrans, CblasNonUnit, static_cast<int>(r), inc, 1.0,
                w, inc, y, static_cast<int>(r));  // with W: OpenBLAS's trmm runs 2-3x faster than its trsm

    // Gather the lower triangle of Z_RR from the ancestors, one run of rows per ancestor supernode.
    buf.zrr.resize(r * r);
    buf.pos.resize(r);
    buf.ends.resize(r);
    double* zrr = buf.zrr.data();
    int64_t *pos = buf.pos.data(), *ends = buf.ends.data();
    for (int64_t a = 0; a < r;) {
      const int64_t anc = m.super_of[rows[a]];
      const int64_t a1k = m.super()[anc], anr = m.pi()[anc + 1] - m.pi()[anc];
      const int64_t a1 = m.ancestor_positions(rows, a, r, anc, pos, ends);
      for (int64_t c = a; c < a1; ++c) {
        const double* zc = block[anc] + (rows[c] - a1k) * anr;
        double* out = zrr + c * r;
        for (int64_t b = c; b < r; b = ends[b]) std::memcpy(out + b, zc + pos[b], sizeof(double) * (ends[b] - b));
      }
      a = a1;
    }

    // Z_RJ = -Z_RR Y, written straight into the rows below the diagonal block of z.
    cblas_dsymm(CblasColMajor, CblasLeft, CblasLower, static_cast<int>(r), inc, -1.0, zrr, static_cast<int>(r),
                y, static_cast<int>(r), 0.0, zs + nc, static_cast<int>(nr));
  }

  // Z_JJ = W^T W - Y^T Z_RJ. The product is symmetric: only its lower triangle is formed, by
  // column panels (half the flops of one full dgemm). The upper triangle stays unset: the
  // descendants' gathers and the entries taken out read the lower triangle only.
  dlauum_("L", &inc, w, &inc, &info, 1);
  for (int64_t c = 0; c < nc; ++c) std::memcpy(zs + c * nr + c, w + c * nc + c, sizeof(double) * (nc - c));
  constexpr int64_t kPanel = 128;
  for (int64_t j0 = 0; r > 0 && j0 < nc; j0 += kPanel) {
    const int64_t jb = std::min(kPanel, nc - j0);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, static_cast<int>(nc - j0), static_cast<int>(jb),
                static_cast<int>(r), -1.0, buf.y.data() + j0 * r, static_cast<int>(r), zs + nc + j0 * nr,
                static_cast<int>(nr), 1.0, zs + j0 * nr + j0, static_cast<int>(nr));
  }
}

void SparseCholesky::Impl::selected_inverse(int threads, const FractionProgress& progress,
                                            const std::function<void(int64_t, const double*)>& take) const {
  const int64_t ns = nsuper();
  const SupernodeTree tree = split_tree(threads, cholesky_detail::inversion_step_flops);
  const std::vector<int64_t>&parent = tree.parent, &first = tree.first, &top = tree.top, &subtrees = tree.subtrees;
  const std::vector<double>& work = tree.work;
  const double total = tree.total;
  const int nthreads = std::max(1, threads);

  // The stack a subtree needs: its largest root path of blocks.
  std::vector<int64_t> size(ns), stack_need(ns, 0);
  for (int64_t sn = 0; sn < ns; ++sn) {
    size[sn] = (super()[sn + 1] - super()[sn]) * (pi()[sn + 1] - pi()[sn]);
    stack_need[sn] += size[sn];  // under the largest of its children's paths
    if (parent[sn] >= 0) stack_need[parent[sn]] = std::max(stack_need[parent[sn]], stack_need[sn]);
  }

  std::atomic<uint64_t> done_units{0};  // work done, in units of total / 2^40
  const double unit = total / double(1ull << 40);
  auto add_done = [&](double amount) { done_units.fetch_add(static_cast<uint64_t>(amount / unit)); };
  auto last_report = Clock::now();
  auto report = [&] {
    if (!progress || seconds_since(last_report) < 0.05) return;
    last_report = Clock::now();
    progress(std::min(1.0, static_cast<double>(done_units.load()) * unit / total));
  };

  // Where each live block is: the top's blocks stay for the whole run (every subtree reads them).
  std::vector<const double*> block(ns, nullptr);
  int64_t top_size = 0;
  for (int64_t sn : top) top_size += size[sn];
  const std::unique_ptr<double[]> top_blocks(new double[std::max<int64_t>(1, top_size)]);
  {
    SelInvBuffers buf;
    BlasThreads blas(nthreads);
    double* next_block = top_blocks.get();
    for (int64_t sn : top) {
      selinv_supernode(sn, block.data(), next_block, buf);
      block[sn] = next_block;
      take(sn, next_block);
      next_block += size[sn];
      add_done(work[sn]);
      report();
    }
  }

  int64_t stack_size = 1;
  for (int64_t root : subtrees) stack_size = std::max(stack_size, stack_need[root]);
  BlasThreads blas(1);
  std::atomic<size_t> next{0};
  run_on_threads(
      std::min<int>(nthreads, static_cast<int>(subtrees.size())),
      [&](bool on_caller, const std::atomic<bool>& stop) {
        SelInvBuffers buf;
        const std::unique_ptr<double[]> stack(new double[stack_size]);
        std::vector<std::pair<int64_t, int64_t>> live;  // (supernode, offset in stack), a root path
        for (size_t t = next++; t < subtrees.size() && !stop; t = next++) {
          const int64_t root = subtrees[t];
          live.clear();
          // Reverse postorder visits a node after its parent; a block is dropped when the walk
          // leaves its subtree.
          for (int64_t sn = root; sn >= first[root] && !stop; --sn) {
            while (!live.empty() && first[live.back().first] > sn) live.pop_back();
            const int64_t offset = live.empty() ? 0 : live.back().second + size[live.back().first];
            double* out = stack.get() + offset;
            selinv_supernode(sn, block.data(), out, buf);
            block[sn] = out;
            take(sn, out);
            live.emplace_back(sn, offset);
            add_done(work[sn]);
            if (on_caller) report();
          }
        }
      },
      report);
  if (progress) progress(1.0);
}

std::vector<double> SparseCholesky::inverse_entries(const std::vector<std::pair<int32_t, int32_t>>& entries,
                                                    int threads, const FractionProgress& progress) const {
  const Impl& m = *impl_;
  m.require_factor("inverse_entries");
  if (m.indefinite) throw Error(Status::internal, "SparseCholesky::inverse_entries: the factor is an LDL^T, not a Cholesky");
  // Each entry as (supernode, offset in that supernode's block), grouped by supernode.
  std::vector<int64_t> offset(entries.size()), owner(entries.size()), start(m.nsuper() + 1, 0);
  for (size_t e = 0; e < entries.size(); ++e) {
    const int64_t at = m.locate(entries[e].first, entries[e].second);
    if (at < 0)
      throw Error(Status::invalid_argument, "inverse_entries: entry (" + std::to_string(entries[e].first) + ", " +
                                               std::to_string(entries[e].second) +
                                               ") is not in the factor's pattern (add it to extra_pattern)");
    owner[e] = std::upper_bound(m.px(), m.px() + m.nsuper() + 1, at) - m.px() - 1;
    offset[e] = at - m.px()[owner[e]];
    ++start[owner[e] + 1];
  }
  std::vector<double> out(entries.size());
  if (entries.empty()) return out;
  for (int64_t sn = 0; sn < m.nsuper(); ++sn) start[sn + 1] += start[sn];
  std::vector<int64_t> order(entries.size()), fill(start.begin(), start.end() - 1);
  for (size_t e = 0; e < entries.size(); ++e) order[fill[owner[e]]++] = static_cast<int64_t>(e);
  m.selected_inverse(resolve_threads(threads), progress, [&](int64_t sn, const double* z) {
    for (int64_t k = start[sn]; k < start[sn + 1]; ++k) out[order[k]] = z[offset[order[k]]];
  });
  return out;
}

}  // namespace tw::fem
