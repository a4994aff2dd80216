// Screen-binned order, the locality pass before pass 1: a counting sort of the particles into
// bins_x x bins_y tiles of the image (at most kScreenBins) by projected centre. Pass 1 then reads
// them bin by bin, so its key reads and atomics stay within one bin's few hundred kilobytes of keys
// (in cache) instead of scattering over a key image larger than the cache. screen_bins_count.comp
// tallies the bins, bin_scan.comp turns tallies into starts, screen_bins_scatter.comp writes each
// particle's index at its bin's cursor. The order within a bin is whatever the atomics give; the
// keys' min does not depend on it, so the image is the same bit for bit.
//
// Each workgroup takes bin_group_items consecutive particles and tallies them in shared memory
// first, so global atomics are one per bin per workgroup rather than one per particle: the
// workgroups take more particles when there are many (raster_params.glsl).
//
// The same passes also sort occlusion culling's survivor list (kBinSurvivors): its spheres
// are binned by the bins stored in BinOf as they were listed (store_survivor), and the order
// they write holds the listed spheres' indices, which rasterize_survivors.comp then draws bin
// by bin.
#ifndef VKI_SCREEN_BINS_GLSL
#define VKI_SCREEN_BINS_GLSL

#include "survivor_list.glsl"

layout(local_size_x = 256) in;

// True: the items are the survivor list's footprints (as many as it holds), not the particles.
layout(constant_id = 2) const bool kBinSurvivors = false;

shared uint local_count[kScreenBins];

uint bin_count() { return pc.params.bins_x * pc.params.bins_y; }

// The bin of particle `index`: where its centre projects, clamped to the image. Particles the
// passes will skip or cull (invalid, centre not in front of the eye) go to bin 0.
uint screen_bin(uint index) {
  RasterParams p = pc.params;
  vec4 sphere = Spheres(p.spheres).s[index];
  if (!sphere_valid(sphere)) return 0u;
  vec3 c = camera_center(sphere);
  if (!(c.z > 0.0)) return 0u;
  vec2 ndc = c.xy / (c.z * vec2(p.tan_x, p.tan_y));
  return pixel_bin(
      vec2((ndc.x + 1.0) * 0.5 * float(p.width), (1.0 - ndc.y) * 0.5 * float(p.height)));
}

// The items to bin: the particles, or the footprints the survivor list holds.
uint binned_items() {
  RasterParams p = pc.params;
  return kBinSurvivors ? Survivors(p.survivors).count : p.count;
}

// The bin of item `item`. Particles: the count pass projects them and stores their bins in
// BinOf, the scatter pass reads them back, so both passes agree on every bin however each
// pipeline's float maths compiled (and the scatter reads 4 bytes a particle instead of 16).
// Footprints' bins were stored as they were listed.
uint item_bin(uint item, bool stored) {
  if (kBinSurvivors || stored) return BinOf(pc.params.bin_of).v[item];
  uint bin = screen_bin(item);
  BinOf(pc.params.bin_of).v[item] = bin;
  return bin;
}

// Tallies this workgroup's items, [first, first + count), in local_count; false (and nothing
// tallied) where the workgroup has none. The grid is rounded up, and for the survivor list sized
// for the most it could hold (ComputeRasterizer::record_screen_bins), so groups past the items
// return at once, the whole workgroup alike, before their first item (which overflows 32 bits
// near 2^32 particles) is used.
bool tally_bins(bool stored, out uint first, out uint count) {
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  uint total = binned_items(), per_group = bin_group_items(total);
  uint groups = total / per_group + (total % per_group != 0u ? 1u : 0u);
  first = group * per_group;
  count = group < groups ? min(per_group, total - first) : 0u;
  if (count == 0u) return false;
  uint lane = gl_LocalInvocationID.x;
  for (uint b = lane; b < bin_count(); b += 256u) local_count[b] = 0u;
  barrier();
  for (uint offset = lane; offset < count; offset += 256u)
    atomicAdd(local_count[item_bin(first + offset, stored)], 1u);
  barrier();
  return true;
}

#endif
