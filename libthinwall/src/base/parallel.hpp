// The one way libthinwall runs work on several threads, and the one thread-count rule.
//
// Rule: a `threads` request of 0 means all cores; a positive request is honoured up to the
// machine's hardware concurrency and silently clamped there (a request of 2^31-1 threads runs on
// every core, it does not ask TBB or the OS for two billion threads). Every parallel loop takes
// the caller's `threads` and runs in a TBB task_arena of resolve_threads(threads) slots; OpenBLAS
// threads are set by the same rule (BlasThreads).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace tw {

// Number of worker threads for a request: 0 (or less) = all cores, else min(threads, cores).
int resolve_threads(int threads);

// Calls body(i) for every i in [begin, end) on resolve_threads(threads) threads (TBB).
template <class Index, class Body>
void parallel_for(Index begin, Index end, int threads, Body&& body) {
  if (!(begin < end)) return;
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] { tbb::parallel_for(begin, end, body); });
}

// Calls body(first, last) over blocks of about `grain` indices covering [0, n), on
// resolve_threads(threads) threads (TBB).
template <class Index, class Body>
void parallel_blocks(Index n, int threads, Index grain, Body&& body) {
  if (!(n > 0)) return;
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<Index>(Index(0), n, grain),
                      [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); });
  });
}

// Sets the number of OpenBLAS threads to resolve_threads(threads) for the scope's lifetime
// (1 inside regions that run their own threads, so the two levels do not oversubscribe).
class BlasThreads {
 public:
  explicit BlasThreads(int threads);
  ~BlasThreads();
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;

 private:
  int previous_;
};

// Runs work(on_caller, stop) on resolve_threads(threads) explicit threads, the calling thread
// being one of them (on_caller true there); work should return soon after stop turns true.
// While the others finish, poll() runs on the caller every few milliseconds (progress,
// cancellation). The first exception thrown by work or poll sets stop and is rethrown once every
// thread has joined. For work that must hold its threads for its whole run (the tree-parallel
// Cholesky factorization and selected inversion hand subtrees out through a shared queue, and
// the caller polls progress meanwhile), which a TBB loop does not promise.
void run_on_threads(int threads, const std::function<void(bool on_caller, const std::atomic<bool>& stop)>& work,
                    const std::function<void()>& poll);

}  // namespace tw
