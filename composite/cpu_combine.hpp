// The CPU combine backend, also the reference the others are checked against: elementwise min
// of 64-bit keys, split over threads for large regions.
#pragma once

#include <cstdint>
#include <span>

namespace vki::composite {

// dst[i] = min(dst[i], src[i]) for every i; the spans must be the same length.
void combine_min(std::span<uint64_t> dst, std::span<const uint64_t> src);

}  // namespace vki::composite
