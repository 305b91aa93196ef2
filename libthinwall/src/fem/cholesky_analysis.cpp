// Symbolic side of SparseCholesky: checking the input, the fill-reducing order (METIS on
// supervariables), CHOLMOD's supernodal analysis, the pattern of L (where an entry of the inverse
// lives), and the elimination tree split for threads. Made once; refactor() reuses it.
#include "fem/cholesky_impl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <string>

namespace tw::fem {
using cholesky_detail::Clock;
using cholesky_detail::seconds_since;
using cholesky_detail::throw_cholmod;

namespace cholesky_detail {

[[noreturn]] void throw_cholmod(const cholmod_common& c, const char* what) {
  if (c.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  throw Error(Status::internal, std::string("CHOLMOD ") + what + " failed with status " + std::to_string(c.status));
}

// Checks the shape, order and finiteness of a lower-triangle CSC matrix.
void check_lower(const LowerCsc& a) {
  const std::string who = "SparseCholesky: ";
  if (a.n <= 0) throw Error(Status::invalid_argument, who + "the matrix has no equations");
  if (a.colptr.size() != static_cast<size_t>(a.n) + 1 || a.colptr[0] != 0 ||
      a.colptr[a.n] != static_cast<int64_t>(a.rowind.size()) || a.rowind.size() != a.values.size())
    throw Error(Status::invalid_argument, who + "inconsistent compressed column arrays");
  for (int32_t j = 0; j < a.n; ++j) {
    if (a.colptr[j + 1] < a.colptr[j]) throw Error(Status::invalid_argument, who + "decreasing column pointers");
    for (int64_t k = a.colptr[j]; k < a.colptr[j + 1]; ++k) {
      const int32_t row = a.rowind[k];
      if (row < j || row >= a.n || (k > a.colptr[j] && row <= a.rowind[k - 1]))
        throw Error(Status::invalid_argument, who + "column " + std::to_string(j) +
                                                 " has rows that are not sorted, unique and in the lower triangle");
      if (!std::isfinite(a.values[k]))
        throw Error(Status::invalid_argument, who + "entry (" + std::to_string(row) + ", " + std::to_string(j) +
                                                 ") is not finite");
    }
  }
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

}  // namespace cholesky_detail

namespace {
using cholesky_detail::SymbolicAnalysis;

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

// Adds the structural zeros of extra to the lower triangle a (both sorted per column).
void merge_pattern(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra,
                   std::vector<int64_t>& colptr, std::vector<int64_t>& rowind, std::vector<double>& values) {
  const int32_t n = a.n;
  std::vector<std::pair<int32_t, int32_t>> cols;  // (column, row), row > column
  cols.reserve(extra.size());
  for (const auto& [i, j] : extra) {
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw Error(Status::invalid_argument, "SparseCholesky: extra pattern entry (" + std::to_string(i) + ", " +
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

// Fill-reducing order by METIS on the graph of supervariables (runs of consecutive equations
// with one pattern, like the translations of a shell node): a graph 3-6 times smaller, ordered in
// a fraction of the time with the quality METIS reaches on the equation graph (which it
// compresses the same way). Empty when the pattern has no supervariables to merge.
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
  cholmod_sparse graph = cholesky_detail::lower_view(ns, std::max<size_t>(1, i.size()), p.data(), i.data(), nullptr);
  std::vector<int64_t> order(ns);
  if (!cholmod_l_metis(&graph, nullptr, 0, 0, order.data(), &c)) throw_cholmod(c, "METIS ordering");

  std::vector<int64_t> perm;
  perm.reserve(n);
  for (int64_t t : order)
    for (int64_t v = first[t]; v < first[t + 1]; ++v) perm.push_back(v);
  return perm;
}

}  // namespace

void SparseCholesky::Impl::analyse(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra_pattern) {
  cholesky_detail::check_lower(a);
  Impl& m = *this;
  m.n = a.n;
  m.pattern_colptr = a.colptr;
  m.pattern_rowind = a.rowind;
  std::vector<int64_t> colptr, rowind;
  std::vector<double> values;
  merge_pattern(a, extra_pattern, colptr, rowind, values);

  cholmod_sparse matrix = cholesky_detail::lower_view(a.n, rowind.size(), colptr.data(), rowind.data(), values.data());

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

  if (!m.factor->is_super) throw Error(Status::internal, "CHOLMOD did not return a supernodal analysis");
  const auto* perm = static_cast<const int64_t*>(m.factor->Perm);
  m.inverse_perm.resize(a.n);
  for (int64_t k = 0; k < a.n; ++k) m.inverse_perm[perm[k]] = k;
  m.super_of.resize(a.n);
  for (int64_t s = 0; s < m.nsuper(); ++s)
    for (int64_t k = m.super()[s]; k < m.super()[s + 1]; ++k) m.super_of[k] = s;
  // The gather in selected_inverse merges sorted row lists: check CHOLMOD's are sorted.
  for (int64_t s = 0; s < m.nsuper(); ++s)
    for (int64_t p = m.pi()[s] + 1; p < m.pi()[s + 1]; ++p)
      if (m.s()[p] <= m.s()[p - 1]) throw Error(Status::internal, "CHOLMOD supernode rows are not sorted");

  // CHOLMOD allocates L's values in its layout; our factorization fills them.
  if (!cholmod_l_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, m.factor, &m.common))
    throw_cholmod(m.common, "factor allocation");
}

SparseCholesky::SparseCholesky(const LowerCsc& a, const std::vector<std::pair<int32_t, int32_t>>& extra_pattern,
                               int threads)
    : impl_(std::make_unique<Impl>()) {
  impl_->analyse(a, extra_pattern);
  impl_->factor_values(a, threads);
}

SparseCholesky::SparseCholesky(const LowerCsc& a, AnalysisOnly) : impl_(std::make_unique<Impl>()) {
  impl_->analyse(a, {});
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

double SparseCholesky::factor_flops() const { return impl_->split_tree(1, cholesky_detail::factor_step_flops).total; }
double SparseCholesky::inversion_flops() const {
  return impl_->split_tree(1, cholesky_detail::inversion_step_flops).total;
}
double SparseCholesky::path_solve_flops(const std::vector<std::pair<int32_t, int32_t>>& entries) const {
  const Impl& m = *impl_;
  const cholesky_detail::SupernodeTree tree = m.split_tree(1, cholesky_detail::factor_step_flops);
  auto supernode = [&](int32_t i) {
    if (i < 0 || i >= m.n) throw Error(Status::invalid_argument, "path_solve_flops: equation out of range");
    return m.super_of[m.inverse_perm[i]];
  };
  auto path_flops = [&](int64_t sn) {
    double f = 0;
    for (; sn >= 0; sn = tree.parent[sn]) {
      const double nc = static_cast<double>(m.super()[sn + 1] - m.super()[sn]);
      const double r = static_cast<double>(m.pi()[sn + 1] - m.pi()[sn]) - nc;
      f += nc * nc + 2 * nc * r;
    }
    return f;
  };
  std::vector<std::pair<int32_t, int64_t>> solves;  // (column j, supernode of i)
  solves.reserve(entries.size());
  for (const auto& [i, j] : entries) solves.emplace_back(j, supernode(i));
  std::sort(solves.begin(), solves.end());
  solves.erase(std::unique(solves.begin(), solves.end()), solves.end());
  double total = 0;
  for (const auto& [j, target] : solves) total += path_flops(supernode(j)) + path_flops(target);
  return total;
}

double SparseCholesky::symbolic_seconds() const { return impl_->symbolic_seconds; }
bool SparseCholesky::reused_analysis() const { return impl_->reused_analysis; }
double SparseCholesky::numeric_seconds() const { return impl_->numeric_seconds; }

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

cholesky_detail::SupernodeTree SparseCholesky::Impl::split_tree(int threads, double (*flops)(double nc, double r)) const {
  const int64_t ns = nsuper();
  cholesky_detail::SupernodeTree tree;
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
      throw Error(Status::internal, "supernodal factor: a row escapes its ancestor's pattern");
    pos[b] = t;
  }
  for (int64_t b = r - 1; b >= a; --b) ends[b] = b + 1 < r && pos[b + 1] == pos[b] + 1 ? ends[b + 1] : b + 1;
  return a1;
}

}  // namespace tw::fem
