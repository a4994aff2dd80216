#version 460
// Occlusion culling's marks from the frame before (RasterOptions::occluder_history), before the
// first marks' sample, once a frame: each hiz tile is marked with the farthest of its pixels'
// depths where this frame draws the particles that the last frame showed there (written by
// shade.comp). In a simulation's next frame the particles have moved a little, so those are
// nearly the front the frame will show, where the sample is half the particles at random; and a
// pixel's own depth bounds its tile much closer than a sphere's centre, which is all
// mark_occluder can take for the tiles a sphere covers. The depths are this frame's spheres' own,
// so they are as safe as any mark: every sphere so tested is drawn exactly, so the key it leaves
// at a pixel is at most the depth found here (less rounding, which the margin covers). An index
// past the frame's particles, or a sphere that moved off its pixel, only marks less well: a
// pixel takes the nearest entry of the tile's four particles, and a tile none of whose particles
// covers one of its pixels is left unmarked.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/hiz.glsl"

// A particle the last frame showed, where this frame has it: its centre in camera space and its
// radius, r = 0 where it cannot mark (none, past the frame's particles, invalid, a splat, or
// one the hiz does not hold).
vec4 shown_sphere(uint particle) {
  if (particle == ~0u) return vec4(0.0);
  RasterParams q = chunk_of(particle);
  uint index = particle - q.first_index;
  if (index >= q.count) return vec4(0.0);
  vec4 sphere = Spheres(q.spheres).s[index];
  if (!sphere_valid(sphere)) return vec4(0.0);
  vec3 c = camera_center(sphere);
  if (splat_rule(c, sphere.w) || !hiz_holds(length(c), sphere.w)) return vec4(0.0);
  return vec4(c, sphere.w);
}

void main() {
  RasterParams p = pc.params;
  uvec2 tiles = hiz_tiles();
  uint tile =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  if (tile >= tiles.x * tiles.y) return;
  // Only tiles of whole pixels take marks, as in mark_occluder: shade.comp wrote no particle for
  // the pixels past the image.
  uvec2 at = uvec2(tile % tiles.x, tile / tiles.x), first = at * kHizTileSide;
  if (first.x + kHizTileSide > p.width || first.y + kHizTileSide > p.height) return;
  uvec4 seen = HistoryTile(p.history + uint64_t(tile) * 16ul).seen;
  vec4 shown[4];
  [[unroll]] for (uint k = 0u; k < 4u; ++k) {
    shown[k] = k > 0u && seen[k] == seen[k - 1u] ? vec4(0.0) : shown_sphere(seen[k]);
  }
  float farthest = 0.0;
  [[unroll]] for (uint pixel = 0u; pixel < 4u; ++pixel) {
    vec3 d = pixel_ray(int(first.x + (pixel & 1u)), int(first.y + pixel / 2u));
    float nearest = uintBitsToFloat(0x7f800000u);  // +inf: no particle covers it
    [[unroll]] for (uint k = 0u; k < 4u; ++k) {
      float t = shown[k].w > 0.0 ? ray_sphere_entry(d, shown[k].xyz, shown[k].w) : -1.0;
      if (t > 0.0) nearest = min(nearest, t);
    }
    farthest = max(farthest, nearest);
  }
  // The same relative margin as the spheres' marks, far wider than the few ulps by which another
  // pipeline's rounding of the same entry may differ. The frame's first marks, one thread a
  // tile: a store, not an atomic.
  if (finite(farthest))
    HizMarks(p.hiz).v[hiz_word(at)] = floatBitsToUint(farthest * (1.0 + 1.0e-4));
}
