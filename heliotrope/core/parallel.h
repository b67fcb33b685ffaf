#pragma once
/// The one worker pool of the studies: indices handed out one at a time, so a slow index
/// cannot leave a worker idle; each index is done by exactly one worker.

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace heliotrope {

/// Calls work(k) for every k in [0, n) on min(threads, n) workers (the caller is one of them).
/// `work` must not throw.
template <typename Fn>
void ParallelFor(long n, int threads, const Fn& work) {
  std::atomic<long> next{0};
  const auto worker = [&] {
    for (long k; (k = next.fetch_add(1, std::memory_order_relaxed)) < n;) work(k);
  };
  const long n_workers = std::max(1L, std::min<long>(threads, n));
  std::vector<std::jthread> pool;
  pool.reserve(static_cast<std::size_t>(n_workers - 1));
  for (long w = 1; w < n_workers; ++w) pool.emplace_back(worker);
  worker();
}

}  // namespace heliotrope
