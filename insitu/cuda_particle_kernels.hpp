// The two CUDA passes the in situ API runs over particles in device memory: the copy-in gather
// (any vki_array layout, float32 or float64, into the shared float4 spheres and float scalars)
// and the reduction behind the auto view, the scalar range and the float32 report (bounds, scalar
// min..max, largest coordinate and mean radius of one rank's particles, without copying them to
// the host). Shared by nvcc (C++17) and C++20 code, so it includes no project header and carries
// no CUDA types.
#pragma once

#include <cstddef>
#include <cstdint>

struct CUstream_st;

namespace vki::insitu::kernels {

// One per-particle value: element i at (char*)data + i * stride (stride already resolved).
struct Component {
  const void* data = nullptr;
  bool is_double = false;
  size_t stride = 0;
};

struct GatherSource {
  Component x, y, z;
  Component radius;  // data null: constant_radius for every particle
  Component scalar;  // data null: no scalar
  double constant_radius = 0;
  uint64_t count = 0;
};

// spheres: count float4 (x, y, z, radius); scalars: count floats, or null without a scalar.
void gather(const GatherSource& source, void* spheres, float* scalars, CUstream_st* stream);

// One block's share of the reduction; combine() folds the blocks' results on the host.
struct Summary {
  uint64_t valid;               // spheres with a finite centre and a positive finite radius
  double lo[3], hi[3];          // over the valid spheres, radii included
  double scalar_lo, scalar_hi;  // over the finite scalars
  double largest, radius_sum;   // the largest |x|, |y| or |z|, and the radii, of the valid spheres
};

constexpr uint32_t kSummaryBlocks = 240;

// Writes kSummaryBlocks partial summaries of `count` float4 spheres (and scalars, or null) into
// the device array `partial`.
void summarize(const void* spheres, const float* scalars, uint64_t count, Summary* partial,
               CUstream_st* stream);

}  // namespace vki::insitu::kernels
