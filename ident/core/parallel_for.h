#pragma once
// One work queue for independent tasks (diagnosis candidates, batch items): each thread takes the
// next index when it is free, so long tasks do not stall the rest.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace hydroid {

/// Runs task(i) for every i in [0, count) on up to `threads` threads, the calling one among them,
/// and returns when all are done. Tasks must not throw (catch inside and record the failure).
template <typename Task>
void parallel_for(std::size_t count, int threads, Task&& task) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) task(i);
  };
  const std::size_t n = std::min(static_cast<std::size_t>(std::max(1, threads)), count);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n; ++t) pool.emplace_back(worker);
  if (n > 0) worker();
  for (auto& thread : pool) thread.join();
}

}  // namespace hydroid
