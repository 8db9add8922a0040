#pragma once
// A minimal fork-join loop for the sdf module (internal).

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace automoma::sdf::internal {

/// Number of threads to use for `requested` (0 = hardware concurrency).
inline int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Calls fn(begin, end, thread) on `num_threads` contiguous chunks of [0, n),
/// chunk t on thread t (thread 0 is the caller). Returns when all are done.
template <typename Fn>
void ParallelFor(std::int64_t n, int num_threads, Fn&& fn) {
  if (n <= 0) return;
  const int threads = static_cast<int>(std::clamp<std::int64_t>(num_threads, 1, n));
  if (threads == 1) {
    fn(std::int64_t{0}, n, 0);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  const std::int64_t chunk = (n + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const std::int64_t begin = std::min(n, t * chunk);
    const std::int64_t end = std::min(n, begin + chunk);
    workers.emplace_back([&fn, begin, end, t] { fn(begin, end, t); });
  }
  fn(std::int64_t{0}, std::min(n, chunk), 0);
  for (auto& w : workers) w.join();
}

}  // namespace automoma::sdf::internal
