// The CPU combine: elementwise min of keys. A min is one load-compare-store per key, so it is
// memory bound and only pays for threads on regions large enough to amortize starting them.
#include "composite/cpu_combine.hpp"

#include <algorithm>
#include <thread>
#include <vector>

#include "util/error.hpp"

namespace vki::composite {

namespace {

// Below this many keys (8 MiB a side) one core finishes before extra threads would have started.
constexpr size_t kThreadedKeys = size_t{1} << 20;

void combine_range(std::span<uint64_t> dst, std::span<const uint64_t> src) {
  for (size_t i = 0; i < dst.size(); ++i) dst[i] = std::min(dst[i], src[i]);
}

}  // namespace

void combine_min(std::span<uint64_t> dst, std::span<const uint64_t> src) {
  VKI_REQUIRE(
      dst.size() == src.size(), Error,
      "combine_min: " << dst.size() << " destination keys but " << src.size() << " source keys");
  const size_t threads = std::max(1u, std::thread::hardware_concurrency());
  if (dst.size() <= kThreadedKeys || threads == 1) {
    combine_range(dst, src);
    return;
  }
  // One chunk a thread; this thread takes the first and the jthreads join on scope exit.
  const size_t chunk = (dst.size() + threads - 1) / threads;
  std::vector<std::jthread> workers;
  workers.reserve(threads - 1);
  for (size_t begin = chunk; begin < dst.size(); begin += chunk) {
    const size_t count = std::min(chunk, dst.size() - begin);
    workers.emplace_back(combine_range, dst.subspan(begin, count), src.subspan(begin, count));
  }
  combine_range(dst.first(chunk), src.first(chunk));
}

}  // namespace vki::composite
