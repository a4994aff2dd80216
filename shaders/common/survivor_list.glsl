// A footprint: a sphere that passed pass 1's tests (common/draw_particle.glsl), and occlusion
// culling's survivor list of them (raster_params.glsl).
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

// The survivor list: the spheres pass 1 kept with small footprints, by index, appended by
// rasterize_occluded_list.comp, with room for every sphere of a chunk, and tested again and drawn
// by rasterize_survivors.comp (in screen-binned order where the key image is larger than the
// cache: common/screen_bins.glsl). An index is 4 bytes where the footprint took 32: the few
// footprints drawn are projected again instead.
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer Survivors {
  uint count;
  uint pad[3];
  uint index[];
};

// Lists the sphere of index `index` (centre c in camera space) at `slot`, and its screen bin
// where the list is to be binned: the binning passes then read 4 bytes a footprint, not its
// sphere. The bin is where the centre projects; a centre rounded across a bin's edge changes only
// the list's order, and one at or behind the eye plane (a sphere crossing it, listed where the
// whole image is below large_threshold) projects to a non-finite point, which pixel_bin's clamps
// take to some bin.
void store_survivor(uint slot, uint index, vec3 c) {
  RasterParams p = pc.params;
  if (p.survivor_bin_of != 0ul) BinOf(p.survivor_bin_of).v[slot] = pixel_bin(image_point(c));
  Survivors(p.survivors).index[slot] = index;
}

// The footprint of listed sphere `index`, projected again as pass 1 did (the same maths, so the
// same box).
Footprint survivor_footprint(uint index) {
  vec4 sphere = Spheres(pc.params.spheres).s[index];
  vec3 c;
  ivec4 box;
  sphere_footprint(sphere, c, box);
  return Footprint(index, sphere.w, c, box, false);
}

// The footprint listed at `slot`.
Footprint load_survivor(uint slot) {
  return survivor_footprint(Survivors(pc.params.survivors).index[slot]);
}

#endif
