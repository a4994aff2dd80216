#version 460
// Screen-binned order, step 2: one workgroup turns the bins' tallies into the first slot of each
// bin in the order (an exclusive prefix sum), written as the bins' cursors. For the shared-tile
// pass (rasterize_tiles.comp) it also cuts every bin into segments of at most kSegmentParticles,
// one workgroup's work each, so a crowded bin is spread over many workgroups.
#extension GL_GOOGLE_include_directive : require

#include "common/raster.glsl"

layout(local_size_x = 256) in;

const uint kPerLane = kScreenBins / 256u;
shared uint sums[256];

// Segments of a bin of `count` particles (no overflow for counts near 2^32).
uint segments_of(uint count) {
  return count / kSegmentParticles + (count % kSegmentParticles != 0u ? 1u : 0u);
}

// The sum of `value` over the lanes before this one.
uint exclusive_scan(uint value) {
  uint lane = gl_LocalInvocationID.x;
  barrier();  // a previous scan's reads of sums are done
  sums[lane] = value;
  barrier();
  for (uint step = 1u; step < 256u; step <<= 1) {  // inclusive scan of the lanes' values
    uint before = lane >= step ? sums[lane - step] : 0u;
    barrier();
    sums[lane] += before;
    barrier();
  }
  return sums[lane] - value;
}

void main() {
  RasterParams p = pc.params;
  ScreenBins bins = ScreenBins(p.bins);
  uint lane = gl_LocalInvocationID.x;
  uint counts[kPerLane], total = 0u, segments = 0u;
  for (uint j = 0u; j < kPerLane; ++j) {
    counts[j] = bins.count[lane * kPerLane + j];
    total += counts[j];
    segments += segments_of(counts[j]);
  }
  uint start = exclusive_scan(total), starts[kPerLane];
  for (uint j = 0u; j < kPerLane; ++j) {
    starts[j] = start;
    bins.cursor[lane * kPerLane + j] = start;
    start += counts[j];
  }
  if (p.segments == 0ul) return;
  BinSegments list = BinSegments(p.segments);
  uint slot = exclusive_scan(segments);
  if (lane == 255u) list.count = slot + segments;
  for (uint j = 0u; j < kPerLane; ++j) {
    for (uint k = 0u; k < segments_of(counts[j]); ++k) {
      uint first = k * kSegmentParticles;
      list.item[slot++] = uvec4(lane * kPerLane + j, starts[j] + first,
                                min(kSegmentParticles, counts[j] - first), 0u);
    }
  }
}
