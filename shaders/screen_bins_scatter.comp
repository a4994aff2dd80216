#version 460
// Screen-binned order, step 3: each workgroup reserves a range of every bin it holds items of,
// then writes their indices there (common/screen_bins.glsl): the particles', also for the survivor
// list, whose slots it reads in order here so that rasterize_survivors.comp need not read them
// in bin order, one dependent load a footprint fewer.
#extension GL_GOOGLE_include_directive : require

#include "common/screen_bins.glsl"

void main() {
  uint first, count;
  if (!tally_bins(true, first, count)) return;
  // The tallies become this workgroup's next free slot in each bin.
  ScreenBins totals = ScreenBins(pc.params.bins);
  for (uint b = gl_LocalInvocationID.x; b < bin_count(); b += 256u)
    if (local_count[b] != 0u) local_count[b] = atomicAdd(totals.cursor[b], local_count[b]);
  barrier();
  Order order = Order(pc.params.order);
  for (uint offset = gl_LocalInvocationID.x; offset < count; offset += 256u) {
    uint item = first + offset;
    uint index = kBinSurvivors ? Survivors(pc.params.survivors).index[item] : item;
    order.v[atomicAdd(local_count[item_bin(item, true)], 1u)] = index;
  }
}
