// A footprint: a sphere that passed pass 1's tests (common/draw_particle.glsl), and occlusion
// culling's survivor list of them on GPUs (raster_params.glsl).
#ifndef VKI_SURVIVOR_LIST_GLSL
#define VKI_SURVIVOR_LIST_GLSL

#include "raster.glsl"

// A sphere that passed pass 1's tests, for the thread that draws it.
struct Footprint {
  uint index;  // in the chunk
  float radius;
  vec3 c;     // centre in camera space
  ivec4 box;  // pixel box, inclusive
  bool large;
};

// The survivor list: small footprints left to draw, two uvec4 each, appended by
// rasterize_occluded_list.comp and drawn by rasterize_survivors.comp (in screen-binned order
// where the key image is larger than the cache: common/screen_bins.glsl).
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer Survivors {
  uint count;  // footprints appended; those from survivor_capacity on were drawn in place
  uint pad[3];
  uvec4 item[];
};

// Whether a footprint fits the list's record: small, with a box of 16-bit extents.
bool listable(Footprint f) {
  return !f.large && f.box.z - f.box.x < 65536 && f.box.w - f.box.y < 65536;
}

// The screen bin of a footprint: where its box's centre lies. Integer maths, the same in every
// pipeline.
uint footprint_bin(ivec4 box) {
  RasterParams p = pc.params;
  uvec2 centre = uvec2(box.xy) + (uvec2(box.zw - box.xy) >> 1);
  uvec2 bin = min(centre / uvec2(p.bin_width, p.bin_height), uvec2(p.bins_x, p.bins_y) - 1u);
  return bin.y * p.bins_x + bin.x;
}

// Lists footprint `f` at `slot`, and its screen bin where the list is to be binned: the binning
// passes then read 4 bytes a footprint instead of its 32.
void store_survivor(uint slot, Footprint f) {
  RasterParams p = pc.params;
  if (p.survivor_bin_of != 0ul) BinOf(p.survivor_bin_of).v[slot] = footprint_bin(f.box);
  Survivors list = Survivors(p.survivors);
  list.item[2u * slot] = uvec4(f.index, floatBitsToUint(f.radius), floatBitsToUint(f.c.xy));
  list.item[2u * slot + 1u] = uvec4(floatBitsToUint(f.c.z), uvec2(f.box.xy),
                                    uint(f.box.z - f.box.x) | uint(f.box.w - f.box.y) << 16);
}

Footprint load_survivor(uint slot) {
  Survivors list = Survivors(pc.params.survivors);
  uvec4 a = list.item[2u * slot], b = list.item[2u * slot + 1u];
  ivec2 first = ivec2(b.yz), extent = ivec2(b.w & 0xffffu, b.w >> 16);
  vec3 c = vec3(uintBitsToFloat(a.zw), uintBitsToFloat(b.x));
  return Footprint(a.x, uintBitsToFloat(a.y), c, ivec4(first, first + extent), false);
}

#endif
