#pragma once
/// The one worker pool of the library (the studies, the campaign runner): indices handed out
/// one at a time, so a slow index cannot leave a worker idle; each index is done by exactly
/// one worker.

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace heliotrope {

/// The most workers a caller may ask for (--threads, the Python module's threads).
inline constexpr int kMaxThreads = 1024;

/// Calls work(k) for every k in [0, n) on min(threads, n) workers (the caller is one of them)
/// and returns when all are done. When a call throws, no worker takes a new index; the calls
/// already running finish, and the first exception thrown is rethrown here.
template <typename Fn>
void ParallelFor(long n, int threads, const Fn& work) {
  std::atomic<long> next{0};
  std::mutex lock;
  std::exception_ptr first_failure;
  const auto worker = [&] {
    for (long k; (k = next.fetch_add(1, std::memory_order_relaxed)) < n;) {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> guard(lock);
        if (!first_failure) first_failure = std::current_exception();
        next.store(n, std::memory_order_relaxed);  // the others stop taking work
        return;
      }
    }
  };
  const long n_workers = std::max(1L, std::min<long>(threads, n));
  {
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(n_workers - 1));
    for (long w = 1; w < n_workers; ++w) pool.emplace_back(worker);
    worker();
  }  // joined
  if (first_failure) std::rethrow_exception(first_failure);
}

}  // namespace heliotrope
