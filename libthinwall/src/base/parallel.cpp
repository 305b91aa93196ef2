// The thread-count rule, OpenBLAS thread control and the explicit-thread runner of parallel.hpp.
#include "base/parallel.hpp"

#include <cblas.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace tw {

int resolve_threads(int threads) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  return threads > 0 ? std::min(threads, cores) : cores;
}

BlasThreads::BlasThreads(int threads) : previous_(openblas_get_num_threads()) {
  openblas_set_num_threads(resolve_threads(threads));
}

BlasThreads::~BlasThreads() { openblas_set_num_threads(previous_); }

void run_on_threads(int threads, const std::function<void(bool, const std::atomic<bool>&)>& work,
                    const std::function<void()>& poll) {
  threads = resolve_threads(threads);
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

}  // namespace tw
