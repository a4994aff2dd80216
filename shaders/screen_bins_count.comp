#version 460
// Screen-binned order, step 1: tally the items of each screen bin (common/screen_bins.glsl).
#extension GL_GOOGLE_include_directive : require

#include "common/screen_bins.glsl"

void main() {
  uint first, count;
  if (!tally_bins(false, first, count)) return;
  ScreenBins totals = ScreenBins(pc.params.bins);
  for (uint b = gl_LocalInvocationID.x; b < bin_count(); b += 256u)
    if (local_count[b] != 0u) atomicAdd(totals.count[b], local_count[b]);
}
