#version 460
// Screen-binned order, step 3: each workgroup reserves a range of every bin it holds particles
// of, then writes their indices there (common/screen_bins.glsl).
#extension GL_GOOGLE_include_directive : require

#include "common/screen_bins.glsl"

shared uint local_start[kScreenBins];

void main() {
  uint first, bins[kBinnedPerThread], ranks[kBinnedPerThread];
  tally_bins(true, first, bins, ranks);
  ScreenBins totals = ScreenBins(pc.params.bins);
  for (uint b = gl_LocalInvocationID.x; b < bin_count(); b += 256u)
    if (local_count[b] != 0u) local_start[b] = atomicAdd(totals.cursor[b], local_count[b]);
  barrier();
  Order order = Order(pc.params.order);
  for (uint k = 0u; k < kBinnedPerThread; ++k)
    if (bins[k] < kScreenBins)
      order.v[local_start[bins[k]] + ranks[k]] = first + k * 256u + gl_LocalInvocationID.x;
}
