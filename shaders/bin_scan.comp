#version 460
// Screen-binned order, step 2: one workgroup turns the bins' tallies into the first slot of each
// bin in the order (an exclusive prefix sum), written as the bins' cursors.
#extension GL_GOOGLE_include_directive : require

#include "common/raster.glsl"

layout(local_size_x = 256) in;

const uint kPerLane = kScreenBins / 256u;
shared uint sums[256];

void main() {
  ScreenBins bins = ScreenBins(pc.params.bins);
  uint lane = gl_LocalInvocationID.x;
  uint counts[kPerLane], total = 0u;
  for (uint j = 0u; j < kPerLane; ++j) {
    counts[j] = bins.count[lane * kPerLane + j];
    total += counts[j];
  }
  sums[lane] = total;
  barrier();
  for (uint step = 1u; step < 256u; step <<= 1) {  // inclusive scan of the lanes' totals
    uint before = lane >= step ? sums[lane - step] : 0u;
    barrier();
    sums[lane] += before;
    barrier();
  }
  uint start = sums[lane] - total;
  for (uint j = 0u; j < kPerLane; ++j) {
    bins.cursor[lane * kPerLane + j] = start;
    start += counts[j];
  }
}
