// The 64-bit pixel key on the host side: (float bits of the positive ray distance) << 32 |
// payload, where the payload is RGBA8 in a colour image or the particle index in an ID image.
// Positive floats order like unsigned integers, so min over keys keeps the nearest surface, with
// ties broken by the smaller payload: the composite of any set of key images is their min.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace vki {

constexpr uint64_t kBackgroundKey = std::numeric_limits<uint64_t>::max();

constexpr uint64_t make_key(float depth, uint32_t payload) {
  return (uint64_t{std::bit_cast<uint32_t>(depth)} << 32) | payload;
}
constexpr float key_depth(uint64_t key) {
  return key == kBackgroundKey ? std::numeric_limits<float>::infinity()
                               : std::bit_cast<float>(static_cast<uint32_t>(key >> 32));
}
constexpr uint32_t key_payload(uint64_t key) { return static_cast<uint32_t>(key); }

}  // namespace vki
