#version 460
// Compute rasterizer, pass 1 in shared key tiles: each workgroup takes one segment of one screen
// bin (bin_scan.comp), draws its particles into the bin's keys held in shared memory, where
// atomics are far cheaper than on the key image, and then merges the tile into the key image
// with one atomic per touched pixel. Pixels outside the bin, and the large pass, use the key
// image directly; min is order-free, so the image is the same bit for bit as without tiles.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#define VKI_SHARED_TILE
#include "common/draw_particle.glsl"

void main() {
  RasterParams p = pc.params;
  BinSegments segments = BinSegments(p.segments);
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (group >= segments.count) return;  // the grid covers the most segments there can be
  uvec4 segment = segments.item[group];
  tile_origin = ivec2((segment.x % p.bins_x) * p.bin_width, (segment.x / p.bins_x) * p.bin_height);
  uint lane = gl_LocalInvocationID.x, pixels = p.bin_width * p.bin_height;
  for (uint k = lane; k < pixels; k += 256u) tile_keys[k] = ~0ul;
  barrier();
  for (uint k = 0u; k < segment.z; k += 256u)
    draw_particle(segment.y + k + lane, k + lane < segment.z);
  barrier();
  for (uint k = lane; k < pixels; k += 256u) {
    uint64_t key = tile_keys[k];
    ivec2 at = tile_origin + ivec2(k % p.bin_width, k / p.bin_width);
    if (key == ~0ul || at.x >= int(p.width) || at.y >= int(p.height)) continue;
    Keys row = key_row(uint(at.y));
    if (key < row.k[at.x]) atomicMin(row.k[at.x], key);
  }
}
