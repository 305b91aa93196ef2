// Supernodal Cholesky on CHOLMOD's analysis, thread-safe multi-RHS solves (CHOLMOD's), and
// supernodal selected inversion.
//
// Numeric factorization (ours, in CHOLMOD's supernodal LL^T layout, so CHOLMOD solves with it):
// right-looking by supernodes. Each block of L starts as its part of A; a supernode, once every
// descendant has updated it, factors its diagonal block (potrf), forms L_RJ, and subtracts
// L_RJ L_RJ^T from its ancestors' blocks. Disjoint subtrees run on different threads (a lock per
// top supernode guards the blocks several of them update), then the top of the tree runs in
// order with multithreaded BLAS. CHOLMOD's own numeric factorization gained 1.15x from the
// second core here (its parallelism is only inside BLAS calls): 9.3 s against 6.0-7.0 s for this
// one on a 50k-vertex bottle.
//
// Selected inversion (Takahashi recurrences): with P A P^T = L L^T and Z = (L L^T)^-1, for each
// supernode J (columns J, rows R below its diagonal block), from the last supernode to the first:
//   Y    = L_RJ L_JJ^-1
//   Z_RJ = -Z_RR Y                        (Z_RR gathered from ancestors: the fill property puts
//   Z_JJ = L_JJ^-T L_JJ^-1 - Y^T Z_RJ      every (R, R) pair inside their part of the pattern)
// Each supernode's block of Z has the layout of its block of L. A supernode only reads its
// ancestors, so disjoint subtrees of the supernodal elimination tree run on different threads;
// the top of the tree (few, large supernodes) runs with multithreaded BLAS instead. Below the
// top, a block lives on its thread's stack only until its subtree is done (the requested entries
// are copied out first): the live blocks are one root path, a fraction of the whole Z, and the
// stack's memory is reused from subtree to subtree instead of faulting in fresh pages.
#include "fem/cholesky.hpp"

#include <cblas.h>
#include <cholmod.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <queue>
#include <string>
#include <thread>

extern "C" {
void dtrtri_(const char* uplo, const char* diag, const int* n, double* a, const int* lda, int* info,
             size_t uplo_len, size_t diag_len);
void dlauum_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t uplo_len);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, size_t uplo_len);
}

namespace tw::fem {

BlasThreads::BlasThreads(int threads) : previous_(openblas_get_num_threads()) {
  openblas_set_num_threads(std::max(1, threads));
}

BlasThreads::~BlasThreads() { openblas_set_num_threads(previous_); }

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

void run_on_threads(int threads, const std::function<void(bool, const std::atomic<bool>&)>& work,
                    const std::function<void()>& poll) {
  std::atomic<bool> stop{false};
  std::atomic<int> running{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto guarded = [&](auto&& body) {
    try {
      body();
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> workers;
  guarded([&] {
    for (int t = 1; t < threads; ++t) {
      ++running;
      try {
        workers.emplace_back([&] {
          guarded([&] { work(false, stop); });
          --running;
        });
      } catch (...) {
        --running;
        throw;
      }
    }
  });
  if (!stop) guarded([&] { work(true, stop); });
  while (running > 0) {
    if (!stop) guarded(poll);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (auto& worker : workers) worker.join();
  if (failure) std::rethrow_exception(failure);
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A cholmod_common set up the way every call of ours needs it (silent, supernodal, METIS).
void start_common(cholmod_common& c) {
  cholmod_l_start(&c);
  c.print = 0;  // never print: errors are reported through tw::Error
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_METIS;
  c.postorder = 1;
}

// One solve's CHOLMOD state: a thread never shares it while a solve runs.
struct SolveWorkspace {
  cholmod_common common;
  cholmod_dense* x = nullptr;
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
  SolveWorkspace() { start_common(common); }
  ~SolveWorkspace() {
    cholmod_l_free_dense(&x, &common);
    cholmod_l_free_dense(&y, &common);
    cholmod_l_free_dense(&e, &common);
    cholmod_l_finish(&common);
  }
};

// Per-thread dense buffers of the selected inversion.
struct SelInvBuffers {
  std::vector<double> inv_diag, y, zrr;
  std::vector<int64_t> pos, ends;
};

// Rows [begin, end) below a supernode's diagonal block that are columns of one ancestor; the
// places of rows b >= begin in that ancestor's row list are at pos[offset + b].
struct UpdateRun {
  int64_t begin, end, ancestor, offset;
};

// Per-thread buffers of the numeric factorization.
struct FactorBuffers {
  std::vector<double> update, inverse;
  std::vector<UpdateRun> runs;
  std::vector<int64_t> pos, ends;
};

// The supernodal elimination tree, postordered (a parent after its children; the subtree of sn
// is [first[sn], sn]), split for the threads: the top (large supernodes, few of them
// independent) runs in order with multithreaded BLAS; below it, whole subtrees go to the threads.
struct SupernodeTree {
  std::vector<int64_t> parent, first;
  std::vector<double> work;          // flops of each supernode's step
  double total = 0;                  // of the whole tree
  std::vector<int64_t> top;          // descending: each after its parent
  std::vector<int64_t> subtrees;     // roots, largest subtree first
};

// Flops of one supernode's factorization step (nc columns, r rows below its diagonal block):
// potrf, the solve for L_RJ, the update L_RJ L_RJ^T (lower half).
double factor_step_flops(double nc, double r) { return nc * nc * nc / 3 + r * nc * nc + r * r * nc + 1; }

// Flops of one supernode's selected-inversion step: trtri + lauum, trmm, symm, the lower half
// of Y^T Z_RJ, and the gather of Z_RR.
double inversion_step_flops(double nc, double r) { return 2 * nc * nc * nc / 3 + 2 * r * nc * nc + 2 * r * r * nc + r * r + 1; }

[[noreturn]] void throw_cholmod(const cholmod_common& c, const char* what) {
  if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  throw Error(TW_ERR_INTERNAL, std::string("CHOLMOD ") + what + " failed with status " + std::to_string(c.status));
}

// The symbolic analysis of one pattern (the METIS ordering and CHOLMOD's symbolic supernodal
// factor), shared by every factorization of that pattern while one of them lives: a second
// model of the same mesh and pattern (another material or thickness) skips ordering and analysis.
struct SymbolicAnalysis {
  std::array<uint64_t, 2> key{};  // two independent 64-bit hashes of the pattern
  cholmod_common common;
  cholmod_factor* symbolic = nullptr;
  SymbolicAnalysis() { start_common(common); }
  ~SymbolicAnalysis() {
    cholmod_l_free_factor(&symbolic, &common);
    cholmod_l_finish(&common);
  }
};

// Hashes of a pattern (n, column pointers, row indices): FNV-1a and a multiply-xorshift mix.
std::array<uint64_t, 2> pattern_key(int64_t n, const std::vector<int64_t>& colptr, const std::vector<int64_t>& rowind) {
  std::array<uint64_t, 2> h{1469598103934665603ull, static_cast<uint64_t>(n) * 0x9e3779b97f4a7c15ull};
  auto add = [&](uint64_t v) {
    h[0] = (h[0] ^ v) * 1099511628211ull;
    h[1] = (h[1] ^ (v + 0x9e3779b97f4a7c15ull + (h[1] << 6) + (h[1] >> 2))) * 0xbf58476d1ce4e5b9ull;
  };
  for (int64_t v : colptr) add(static_cast<uint64_t>(v));
  for (int64_t v : rowind) add(static_cast<uint64_t>(v));
  return h;
}

// The live analyses, looked up by pattern key.
std::mutex analyses_mutex;
std::vector<std::weak_ptr<SymbolicAnalysis>> live_analyses;

std::shared_ptr<SymbolicAnalysis> find_analysis(const std::array<uint64_t, 2>& key) {
  std::lock_guard<std::mutex> lock(analyses_mutex);
  live_analyses.erase(std::remove_if(live_analyses.begin(), live_analyses.end(),
                                     [](const std::weak_ptr<SymbolicAnalysis>& a) { return a.expired(); }),
                      live_analyses.end());
  for (const auto& weak : live_analyses)
    if (auto analysis = weak.lock(); analysis && analysis->key == key) return analysis;
  return nullptr;
}

void remember_analysis(const std::shared_ptr<SymbolicAnalysis>& analysis) {
  std::lock_guard<std::mutex> lock(analyses_mutex);
  live_analyses.push_back(analysis);
}

}  // namespace

struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  int32_t n = 0;
  double symbolic_seconds = 0, numeric_seconds = 0;
  std::shared_ptr<SymbolicAnalysis> analysis;  // this pattern's, shared with other factors of it
  bool reused_analysis = false;
  std::vector<int64_t> inverse_perm;  // original equation -> position in elimination order
  std::vector<int64_t> super_of;      // position in elimination order -> supernode
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<SolveWorkspace>> pool;

  Impl() { start_common(common); }
  ~Impl() {
    pool.clear();
    cholmod_l_free_factor(&factor, &common);
    cholmod_l_finish(&common);
  }

  const int64_t* super() const { return static_cast<const int64_t*>(factor->super); }
  const int64_t* pi() const { return static_cast<const int64_t*>(factor->pi); }
  const int64_t* px() const { return static_cast<const int64_t*>(factor->px); }
  const int64_t* s() const { return static_cast<const int64_t*>(factor->s); }
  const double* x() const { return static_cast<const double*>(factor->x); }
  int64_t nsuper() const { return static_cast<int64_t>(factor->nsuper); }

  // Offset of entry (i, j) of the inverse (original numbering) in the layout of L, -1 if absent.
  int64_t locate(int32_t i, int32_t j) const;
  // rows[a..r) are sorted rows below some supernode's diagonal block, rows[a] a column of
  // ancestor anc: pos[b] becomes the place of rows[b] in anc's row list, for b in [a, r), and
  // ends[b] the end of the stretch of b where those places are consecutive (so a scatter or
  // gather moves contiguous pieces). Returns the end of the run of rows that are anc's columns.
  int64_t ancestor_positions(const int64_t* rows, int64_t a, int64_t r, int64_t anc, int64_t* pos,
                             int64_t* ends) const;
  // The supernodal elimination tree with the work of each supernode (flops(nc, r)), split for
  // `threads` threads (SupernodeTree).
  SupernodeTree split_tree(int threads, double (*flops)(double nc, double r)) const;
  // Numeric factorization of a (original numbering) into factor->x, CHOLMOD's supernodal LL^T
  // layout: independent subtrees on threads, the top of the tree with multithreaded BLAS.
  void factorize(const LowerCsc& a, int threads);
  // Factors supernode sn (its block of L holds A plus every descendant's update) and subtracts
  // its update L_R L_R^T from its ancestors' blocks; locks[anc] guards a shared ancestor.
  void factor_supernode(int64_t sn, FactorBuffers& buf, std::vector<std::mutex>* locks,
                        const std::vector<char>& shared);
  // Refuses a numerically singular matrix: rounding leaves the pivot of an unsupported mode tiny
  // but positive, so a pivot below 1e-12 x its diagonal entry counts as not positive.
  void check_pivots(const LowerCsc& a) const;
  // The Takahashi step of supernode sn: fills its block of Z (out, the layout of its block of L)
  // from L and the blocks of its ancestors (block[a] for every ancestor a).
  void selinv_supernode(int64_t sn, const double* const* block, double* out, SelInvBuffers& buf) const;
  // Z = (L L^T)^-1 on the pattern of L, supernode by supernode; take(sn, z_sn) is called once per
  // supernode (on any worker thread) while its block is alive, to copy out what the caller needs.
  void selected_inverse(int threads, const FractionProgress& progress,
                        const std::function<void(int64_t, const double*)>& take) const;
};

namespace {

// Adds the structural zeros of extra to the lower triangle a (both sorted per column).
void merge_pattern(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra,
                   std::vector<int64_t>& colptr, std::vector<int64_t>& rowind, std::vector<double>& values) {
  const int32_t n = a.n;
  std::vector<std::pair<int32_t, int32_t>> cols;  // (column, row), row > column
  cols.reserve(extra.size());
  for (const auto& [i, j] : extra) {
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw Error(TW_ERR_INVALID_ARGUMENT, "SparseCholesky: extra pattern entry (" + std::to_string(i) + ", " +
                                               std::to_string(j) + ") is outside the " + std::to_string(n) +
                                               "-equation matrix");
    if (i != j) cols.emplace_back(std::min(i, j), std::max(i, j));
  }
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());

  colptr.assign(n + 1, 0);
  rowind.clear();
  values.clear();
  rowind.reserve(a.rowind.size() + cols.size());
  values.reserve(a.rowind.size() + cols.size());
  size_t e = 0;
  for (int32_t j = 0; j < n; ++j) {
    int64_t k = a.colptr[j];
    const int64_t end = a.colptr[j + 1];
    while (k < end || (e < cols.size() && cols[e].first == j)) {
      const bool from_extra = e < cols.size() && cols[e].first == j;
      if (k < end && (!from_extra || a.rowind[k] <= cols[e].second)) {
        if (from_extra && a.rowind[k] == cols[e].second) ++e;  // already present
        rowind.push_back(a.rowind[k]);
        values.push_back(a.values[k]);
        ++k;
      } else {
        rowind.push_back(cols[e].second);
        values.push_back(0.0);
        ++e;
      }
    }
    colptr[j + 1] = static_cast<int64_t>(rowind.size());
  }
}

// Checks the shape, order and finiteness of a lower-triangle CSC matrix.
void check_lower(const LowerCsc& a) {
  const std::string who = "SparseCholesky: ";
  if (a.n <= 0) throw Error(TW_ERR_INVALID_ARGUMENT, who + "the matrix has no equations");
  if (a.colptr.size() != static_cast<size_t>(a.n) + 1 || a.colptr[0] != 0 ||
      a.colptr[a.n] != static_cast<int64_t>(a.rowind.size()) || a.rowind.size() != a.values.size())
    throw Error(TW_ERR_INVALID_ARGUMENT, who + "inconsistent compressed column arrays");
  for (int32_t j = 0; j < a.n; ++j) {
    if (a.colptr[j + 1] < a.colptr[j]) throw Error(TW_ERR_INVALID_ARGUMENT, who + "decreasing column pointers");
    for (int64_t k = a.colptr[j]; k < a.colptr[j + 1]; ++k) {
      const int32_t row = a.rowind[k];
      if (row < j || row >= a.n || (k > a.colptr[j] && row <= a.rowind[k - 1]))
        throw Error(TW_ERR_INVALID_ARGUMENT, who + "column " + std::to_string(j) +
                                                 " has rows that are not sorted, unique and in the lower triangle");
      if (!std::isfinite(a.values[k]))
        throw Error(TW_ERR_INVALID_ARGUMENT, who + "entry (" + std::to_string(row) + ", " + std::to_string(j) +
                                                 ") is not finite");
    }
  }
}

// Fill-reducing order by METIS on the graph of supervariables (runs of consecutive equations
// with one pattern, like the translations of a shell node): a graph 3-6 times smaller, ordered in
// a fraction of the time with the quality METIS reaches on the equation graph (which it
// compresses the same way). Empty when the pattern has no supervariables to merge.
// A CHOLMOD view (no copy) of a sorted, packed lower triangle with int64 indices; values NULL
// makes it a pattern.
cholmod_sparse lower_view(int64_t n, size_t nzmax, int64_t* colptr, int64_t* rowind, double* values) {
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<size_t>(n);
  view.nzmax = nzmax;
  view.p = colptr;
  view.i = rowind;
  view.x = values;
  view.stype = -1;
  view.itype = CHOLMOD_LONG;
  view.xtype = values ? CHOLMOD_REAL : CHOLMOD_PATTERN;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

std::vector<int64_t> supervariable_order(const std::vector<int64_t>& colptr, const std::vector<int64_t>& rowind,
                                         int64_t n, cholmod_common& c) {
  // Symmetric adjacency without the diagonal; each list comes out sorted (columns ascending).
  std::vector<int64_t> start(n + 1, 0);
  for (int64_t j = 0; j < n; ++j)
    for (int64_t k = colptr[j]; k < colptr[j + 1]; ++k)
      if (rowind[k] != j) ++start[j + 1], ++start[rowind[k] + 1];
  for (int64_t j = 0; j < n; ++j) start[j + 1] += start[j];
  std::vector<int32_t> adj(start[n]);
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (int64_t j = 0; j < n; ++j)
    for (int64_t k = colptr[j]; k < colptr[j + 1]; ++k)
      if (rowind[k] != j) {
        adj[fill[rowind[k]]++] = static_cast<int32_t>(j);
        adj[fill[j]++] = static_cast<int32_t>(rowind[k]);
      }
  // v and v + 1 share a supervariable when adj(v) + {v} == adj(v + 1) + {v + 1}.
  auto same = [&](int64_t v) {
    const int32_t *a = adj.data() + start[v], *ae = adj.data() + start[v + 1];
    const int32_t *b = adj.data() + start[v + 1], *be = adj.data() + start[v + 2];
    if (!std::binary_search(a, ae, static_cast<int32_t>(v + 1))) return false;
    while (true) {
      while (a != ae && *a == v + 1) ++a;
      while (b != be && *b == v) ++b;
      if (a == ae || b == be) return a == ae && b == be;
      if (*a++ != *b++) return false;
    }
  };
  std::vector<int64_t> first{0};  // first equation of each supervariable
  std::vector<int64_t> sv_of(n);
  for (int64_t v = 0; v < n; ++v) {
    if (v > 0 && !same(v - 1)) first.push_back(v);
    sv_of[v] = static_cast<int64_t>(first.size()) - 1;
  }
  const int64_t ns = static_cast<int64_t>(first.size());
  if (2 * ns > n) return {};
  first.push_back(n);

  // Lower triangle of the supervariable graph (neighbour lists stay sorted: sv_of is monotone).
  std::vector<int64_t> p(ns + 1, 0), i;
  i.reserve(start[n] / 9 + ns);
  for (int64_t t = 0; t < ns; ++t) {
    const int64_t v = first[t];
    for (int64_t k = start[v]; k < start[v + 1]; ++k) {
      const int64_t u = sv_of[adj[k]];
      if (u > t && (i.size() == static_cast<size_t>(p[t]) || i.back() != u)) i.push_back(u);
    }
    p[t + 1] = static_cast<int64_t>(i.size());
  }
  cholmod_sparse graph = lower_view(ns, std::max<size_t>(1, i.size()), p.data(), i.data(), nullptr);
  std::vector<int64_t> order(ns);
  if (!cholmod_l_metis(&graph, nullptr, 0, 0, order.data(), &c)) throw_cholmod(c, "METIS ordering");

  std::vector<int64_t> perm;
  perm.reserve(n);
  for (int64_t t : order)
    for (int64_t v = first[t]; v < first[t + 1]; ++v) perm.push_back(v);
  return perm;
}

}  // namespace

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

SparseCholesky::SparseCholesky(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra_pattern,
                               int threads)
    : impl_(std::make_unique<Impl>()) {
  check_lower(a);
  Impl& m = *impl_;
  m.n = a.n;
  std::vector<int64_t> colptr, rowind;
  std::vector<double> values;
  merge_pattern(a, extra_pattern, colptr, rowind, values);

  cholmod_sparse matrix = lower_view(a.n, rowind.size(), colptr.data(), rowind.data(), values.data());

  auto start = Clock::now();
  const std::array<uint64_t, 2> key = pattern_key(a.n, colptr, rowind);
  m.analysis = find_analysis(key);
  m.reused_analysis = m.analysis != nullptr;
  if (m.reused_analysis) {
    m.factor = cholmod_l_copy_factor(m.analysis->symbolic, &m.common);
  } else {
    std::vector<int64_t> order = supervariable_order(colptr, rowind, a.n, m.common);
    if (!order.empty()) {
      m.common.method[0].ordering = CHOLMOD_GIVEN;
      m.factor = cholmod_l_analyze_p(&matrix, order.data(), nullptr, 0, &m.common);
    } else {
      m.factor = cholmod_l_analyze(&matrix, &m.common);
    }
    if (m.factor) {
      m.analysis = std::make_shared<SymbolicAnalysis>();
      m.analysis->key = key;
      m.analysis->symbolic = cholmod_l_copy_factor(m.factor, &m.analysis->common);
      if (!m.analysis->symbolic) throw_cholmod(m.analysis->common, "copy of the symbolic analysis");
      remember_analysis(m.analysis);
    }
  }
  if (!m.factor) throw_cholmod(m.common, "symbolic analysis");
  m.symbolic_seconds = seconds_since(start);

  if (!m.factor->is_super) throw Error(TW_ERR_INTERNAL, "CHOLMOD did not return a supernodal analysis");
  const auto* perm = static_cast<const int64_t*>(m.factor->Perm);
  m.inverse_perm.resize(a.n);
  for (int64_t k = 0; k < a.n; ++k) m.inverse_perm[perm[k]] = k;
  m.super_of.resize(a.n);
  for (int64_t s = 0; s < m.nsuper(); ++s)
    for (int64_t k = m.super()[s]; k < m.super()[s + 1]; ++k) m.super_of[k] = s;
  // The gather in selected_inverse merges sorted row lists: check CHOLMOD's are sorted.
  for (int64_t s = 0; s < m.nsuper(); ++s)
    for (int64_t p = m.pi()[s] + 1; p < m.pi()[s + 1]; ++p)
      if (m.s()[p] <= m.s()[p - 1]) throw Error(TW_ERR_INTERNAL, "CHOLMOD supernode rows are not sorted");

  // CHOLMOD allocates L's values in its layout; our factorization fills them.
  start = Clock::now();
  if (!cholmod_l_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, m.factor, &m.common))
    throw_cholmod(m.common, "factor allocation");
  m.factorize(a, resolve_threads(threads));
  m.numeric_seconds = seconds_since(start);
  m.check_pivots(a);
}

SparseCholesky::~SparseCholesky() = default;

int32_t SparseCholesky::size() const { return impl_->n; }

int64_t SparseCholesky::factor_nonzeros() const {
  // Entries of the lower triangle of L: each supernode holds a trapezoid.
  const Impl& m = *impl_;
  int64_t total = 0;
  for (int64_t s = 0; s < m.nsuper(); ++s) {
    const int64_t nc = m.super()[s + 1] - m.super()[s], nr = m.pi()[s + 1] - m.pi()[s];
    total += nc * (nc + 1) / 2 + (nr - nc) * nc;
  }
  return total;
}

double SparseCholesky::factor_flops() const { return impl_->split_tree(1, factor_step_flops).total; }
double SparseCholesky::inversion_flops() const { return impl_->split_tree(1, inversion_step_flops).total; }
double SparseCholesky::symbolic_seconds() const { return impl_->symbolic_seconds; }
bool SparseCholesky::reused_analysis() const { return impl_->reused_analysis; }
double SparseCholesky::numeric_seconds() const { return impl_->numeric_seconds; }

void SparseCholesky::solve(const double* b, int32_t k, double* x) const {
  if (k <= 0) return;
  const Impl& m = *impl_;
  std::unique_ptr<SolveWorkspace> ws;
  {
    std::lock_guard<std::mutex> lock(m.pool_mutex);
    if (!m.pool.empty()) {
      ws = std::move(m.pool.back());
      m.pool.pop_back();
    }
  }
  if (!ws) ws = std::make_unique<SolveWorkspace>();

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

int64_t SparseCholesky::Impl::locate(int32_t i, int32_t j) const {
  if (i < 0 || j < 0 || i >= n || j >= n) return -1;
  int64_t p = inverse_perm[i], q = inverse_perm[j];
  if (p < q) std::swap(p, q);
  const int64_t sn = super_of[q];
  const int64_t k1 = super()[sn], k2 = super()[sn + 1];
  const int64_t nr = pi()[sn + 1] - pi()[sn];
  int64_t row;
  if (p < k2) {
    row = p - k1;
  } else {
    const int64_t* first = s() + pi()[sn] + (k2 - k1);
    const int64_t* last = s() + pi()[sn + 1];
    const int64_t* it = std::lower_bound(first, last, p);
    if (it == last || *it != p) return -1;
    row = it - (s() + pi()[sn]);
  }
  return px()[sn] + (q - k1) * nr + row;
}

bool SparseCholesky::in_pattern(int32_t i, int32_t j) const { return impl_->locate(i, j) >= 0; }

SupernodeTree SparseCholesky::Impl::split_tree(int threads, double (*flops)(double nc, double r)) const {
  const int64_t ns = nsuper();
  SupernodeTree tree;
  tree.parent.assign(ns, -1);
  tree.first.resize(ns);
  tree.work.resize(ns);
  std::vector<double> subtree(ns, 0.0);
  std::vector<std::vector<int64_t>> children(ns);
  for (int64_t sn = 0; sn < ns; ++sn) {
    const int64_t nc = super()[sn + 1] - super()[sn], nr = pi()[sn + 1] - pi()[sn];
    tree.work[sn] = flops(static_cast<double>(nc), static_cast<double>(nr - nc));
    if (nr > nc) tree.parent[sn] = super_of[s()[pi()[sn] + nc]];
    tree.first[sn] = sn;
  }
  for (int64_t sn = 0; sn < ns; ++sn) {
    subtree[sn] += tree.work[sn];
    const int64_t p = tree.parent[sn];
    if (p < 0) {
      tree.total += subtree[sn];
      continue;
    }
    subtree[p] += subtree[sn];
    tree.first[p] = std::min(tree.first[p], tree.first[sn]);
    children[p].push_back(sn);
  }
  auto smaller = [&](int64_t x, int64_t y) { return subtree[x] < subtree[y]; };
  std::priority_queue<int64_t, std::vector<int64_t>, decltype(smaller)> heap(smaller);
  for (int64_t sn = 0; sn < ns; ++sn)
    if (tree.parent[sn] < 0) heap.push(sn);
  const int nthreads = std::max(1, threads);
  const double threshold = nthreads == 1 ? 2 * tree.total : tree.total / (8.0 * nthreads);
  while (!heap.empty() && subtree[heap.top()] > threshold) {
    const int64_t sn = heap.top();
    heap.pop();
    tree.top.push_back(sn);
    for (int64_t child : children[sn]) heap.push(child);
  }
  while (!heap.empty()) {
    tree.subtrees.push_back(heap.top());
    heap.pop();
  }
  std::sort(tree.top.rbegin(), tree.top.rend());
  return tree;
}

int64_t SparseCholesky::Impl::ancestor_positions(const int64_t* rows, int64_t a, int64_t r, int64_t anc,
                                                 int64_t* pos, int64_t* ends) const {
  const int64_t a1k = super()[anc], a2k = super()[anc + 1];
  const int64_t anr = pi()[anc + 1] - pi()[anc];
  const int64_t* arows = s() + pi()[anc];
  int64_t a1 = a;
  while (a1 < r && rows[a1] < a2k) {
    pos[a1] = rows[a1] - a1k;
    ++a1;
  }
  for (int64_t b = a1, t = a2k - a1k; b < r; ++b) {
    while (t < anr && arows[t] < rows[b]) ++t;
    if (t == anr || arows[t] != rows[b])
      throw Error(TW_ERR_INTERNAL, "supernodal factor: a row escapes its ancestor's pattern");
    pos[b] = t;
  }
  for (int64_t b = r - 1; b >= a; --b) ends[b] = b + 1 < r && pos[b + 1] == pos[b] + 1 ? ends[b + 1] : b + 1;
  return a1;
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

  const SupernodeTree tree = split_tree(threads, factor_step_flops);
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

void SparseCholesky::Impl::factor_supernode(int64_t sn, FactorBuffers& buf, std::vector<std::mutex>* locks,
                                            const std::vector<char>& shared) {
  const int64_t k1 = super()[sn], k2 = super()[sn + 1];
  const int64_t nc = k2 - k1, nr = pi()[sn + 1] - pi()[sn], r = nr - nc;
  double* l = static_cast<double*>(factor->x) + px()[sn];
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
  // L_RJ = A_RJ L_JJ^-T. Below wide blocks as a product with the inverse W = L_JJ^-1: OpenBLAS's
  // trmm runs 2-3x faster than its trsm at these shapes (measured at 2000 x 64 and 2000 x 256),
  // and W costs a sixth of the product or less.
  double* below = l + nc;
  if (r >= 2 * nc) {
    buf.inverse.resize(nc * nc);
    double* w = buf.inverse.data();
    for (int64_t c = 0; c < nc; ++c) std::memcpy(w + c * nc + c, l + c * nr + c, sizeof(double) * (nc - c));
    dtrtri_("L", "N", &inc, w, &inc, &info, 1, 1);
    if (info != 0) throw Error(TW_ERR_INTERNAL, "factorization: singular diagonal block after a positive pivot");
    cblas_dtrmm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, static_cast<int>(r), inc, 1.0, w,
                inc, below, ldl);
  } else {
    cblas_dtrsm(CblasColMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, static_cast<int>(r), inc, 1.0, l,
                ldl, below, ldl);
  }

  // The update L_R L_R^T goes to the ancestors by runs of rows (a run: the rows that are one
  // ancestor's columns; a column of the update lands in that ancestor's block). First the place
  // of every row in each run's ancestor, then the update in panels of columns across the runs
  // (syrk on the panel's square, gemm below: large products even where runs are short), each
  // subtracted at once.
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
    cblas_dsyrk(CblasColMajor, CblasLower, CblasNoTrans, static_cast<int>(w), inc, 1.0, below + c0, ldl, 0.0, u,
                static_cast<int>(h));
    if (h > w)
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasTrans, static_cast<int>(h - w), static_cast<int>(w), inc, 1.0,
                  below + c0 + w, ldl, below + c0, ldl, 0.0, u + w, static_cast<int>(h));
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
  if (info != 0) throw Error(TW_ERR_INTERNAL, "selected inversion: singular diagonal block of the factor");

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
  const SupernodeTree tree = split_tree(threads, inversion_step_flops);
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
  // Each entry as (supernode, offset in that supernode's block), grouped by supernode.
  std::vector<int64_t> offset(entries.size()), owner(entries.size()), start(m.nsuper() + 1, 0);
  for (size_t e = 0; e < entries.size(); ++e) {
    const int64_t at = m.locate(entries[e].first, entries[e].second);
    if (at < 0)
      throw Error(TW_ERR_INVALID_ARGUMENT, "inverse_entries: entry (" + std::to_string(entries[e].first) + ", " +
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
