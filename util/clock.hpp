// Wall-clock stage timing in milliseconds, the unit every report of ours uses.
#pragma once

#include <chrono>

namespace vki {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace vki
