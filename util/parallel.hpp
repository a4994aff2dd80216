// Splits [0, n) into contiguous ranges run on up to one thread per core, for host loops over
// millions of particles (conversion before upload). Small ranges stay on the calling thread,
// where starting threads would cost more than the loop.
#pragma once

#include <sched.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

namespace vki {

// The cores this process may run on: under mpirun with binding, a rank's own, not the node's.
inline unsigned usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

template <class Body>  // body(begin, end)
void parallel_for(uint64_t n, const Body& body, uint64_t min_per_thread = 1 << 16) {
  const uint64_t cores = usable_cores();
  const uint64_t threads =
      std::clamp<uint64_t>(n / min_per_thread, 1, std::min<uint64_t>(cores, 16));
  if (threads == 1) {
    body(uint64_t{0}, n);
    return;
  }
  std::vector<std::jthread> pool;
  for (uint64_t t = 0; t < threads; ++t)
    pool.emplace_back([&body, n, threads, t] { body(n * t / threads, n * (t + 1) / threads); });
}

// memcpy on all cores, in ranges of at least 4 MiB: one thread's copy reaches a fraction of the
// host's memory bandwidth, and a 64 MiB frame is milliseconds of it.
inline void parallel_copy(std::byte* to, const std::byte* from, size_t n) {
  parallel_for(
      n, [&](uint64_t begin, uint64_t end) { std::memcpy(to + begin, from + begin, end - begin); },
      uint64_t{4} << 20);
}

}  // namespace vki
