#include "composite/partition.hpp"

#include <algorithm>
#include <cmath>

#include "render/camera.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

uint64_t mix(uint64_t x) {  // splitmix64 finalizer: a fixed, well-spread hash
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

Partition parse_partition(const std::string& text) {
  if (text == "slab-x") return Partition::SlabX;
  if (text == "slab-y") return Partition::SlabY;
  if (text == "slab-z") return Partition::SlabZ;
  if (text == "interleaved") return Partition::Interleaved;
  if (text == "random") return Partition::Random;
  if (text == "none") return Partition::None;
  throw UsageError(
      "--partition: expected slab-x, slab-y, slab-z, interleaved, random or none, got '" + text +
      "'");
}

const char* partition_name(Partition partition) {
  switch (partition) {
    case Partition::SlabX:
      return "slab-x";
    case Partition::SlabY:
      return "slab-y";
    case Partition::SlabZ:
      return "slab-z";
    case Partition::Interleaved:
      return "interleaved";
    case Partition::Random:
      return "random";
    case Partition::None:
      return "none";
  }
  return "?";
}

Particles take_share(const Particles& all, Partition partition, int rank, int ranks) {
  VKI_REQUIRE(ranks >= 1 && rank >= 0 && rank < ranks, Error,
              "bad rank " << rank << " of " << ranks);
  if (partition == Partition::None || ranks == 1) return all;
  Bounds bounds = particle_bounds(all);
  const int axis = partition == Partition::SlabX ? 0 : partition == Partition::SlabY ? 1 : 2;
  const double lo = bounds.empty ? 0 : bounds.lo[axis], hi = bounds.empty ? 1 : bounds.hi[axis];
  auto owner = [&](size_t i) -> int {
    const Sphere& s = all.spheres[i];
    double coordinate = axis == 0 ? s.x : axis == 1 ? s.y : s.z;
    switch (partition) {
      case Partition::Interleaved:
        return static_cast<int>(i % ranks);
      case Partition::Random:
        return static_cast<int>(mix(i) % ranks);
      default: {
        if (!std::isfinite(coordinate) || !(hi > lo)) return static_cast<int>(i % ranks);
        double t = (coordinate - lo) / (hi - lo);
        return std::clamp(static_cast<int>(t * ranks), 0, ranks - 1);
      }
    }
  };
  Particles share;
  share.source = all.source;
  share.input_was_float32 = all.input_was_float32;
  for (size_t i = 0; i < all.size(); ++i) {
    if (owner(i) != rank) continue;
    share.spheres.push_back(all.spheres[i]);
    if (all.has_scalar()) share.scalar.push_back(all.scalar[i]);
    share.global_index.push_back(all.global_index.empty() ? static_cast<uint32_t>(i)
                                                          : all.global_index[i]);
  }
  return share;
}

}  // namespace vki::composite
