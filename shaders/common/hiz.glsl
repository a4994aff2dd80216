// Occlusion culling's hiz (raster_params.glsl): the least mark of every kHizTileSide x
// kHizTileSide pixel tile, a bound on the farthest key the tile holds once the frame is drawn.
// 2 x 2 tiles share one uvec4 (a block, kHizBlockSide pixels square), the blocks row-major: a
// sphere's test reads the blocks its box touches, one 16-byte load each, mostly four. Loads, not
// bytes, bound the test (docs/performance.md): row-major tiles took as many loads for a quarter
// of the marks.
#ifndef VKI_HIZ_GLSL
#define VKI_HIZ_GLSL

#include "raster.glsl"

#extension GL_EXT_control_flow_attributes : require

layout(buffer_reference, scalar, buffer_reference_align = 16) buffer HizBlocks { uvec4 b[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer HizMarks { uint v[]; };

// True on CPU devices: lavapipe (Mesa 22.3, LLVM 15) leaves memory unchanged by a 32-bit atomicMin
// through a buffer reference, so the marks go in by compare-and-swap there. GPUs take atomicMin,
// which an H100 measured 1.11x faster for the marks in input order, and more where neighbouring
// threads mark the same tiles (docs/performance.md). Id 4: the pass-1 constants hold 0 to 3.
layout(constant_id = 4) const bool kMarksBySwap = false;

// The word of tile `tile` in the hiz: its block's, then x fastest within the block.
uint hiz_word(uvec2 tile) {
  uvec2 block = tile >> 1u;
  return (block.y * pc.params.hiz_blocks_x + block.x) * 4u + (tile.y & 1u) * 2u + (tile.x & 1u);
}

// The hiz tiles across and down the image: its blocks', two each way. The words past them hold
// the dilated marks of hiz_dilate.comp, where the culling pass lists (dilated_hidden).
uvec2 hiz_tiles() {
  RasterParams p = pc.params;
  return uvec2(p.hiz_blocks_x, (p.height + kHizBlockSide - 1u) / kHizBlockSide) * 2u;
}

// Whether the culling pass tests a sphere against its centre's coarse word before its own
// (dilated_hidden; RasterOptions::coarse_words). Id 8.
layout(constant_id = 8) const bool kCoarseWords = true;

// The coarse words across the image: one a kCoarseTiles square of hiz tiles (hiz_dilate.comp).
uint coarse_across() { return (hiz_tiles().x + kCoarseTiles - 1u) / kCoarseTiles; }

// The coarse word of the square that holds hiz tile `tile`: after the marks and their dilations.
uint coarse_word(uvec2 tile) {
  uvec2 tiles = hiz_tiles(), square = tile / kCoarseTiles;
  return 2u * tiles.x * tiles.y + square.y * coarse_across() + square.x;
}

// Lowers hiz tile `tile` to `mark`, unless it is as low already.
void lower_tile(uvec2 tile, uint mark) {
  HizMarks hiz = HizMarks(pc.params.hiz);
  uint word = hiz_word(tile), seen = hiz.v[word];
  if (!kMarksBySwap) {
    if (mark < seen) atomicMin(hiz.v[word], mark);
    return;
  }
  while (mark < seen) {
    uint was = atomicCompSwap(hiz.v[word], seen, mark);
    if (was == seen) return;
    seen = was;
  }
}

// Whether the hiz may hold a sphere whose centre is `len` from the eye (radius r): not one the
// eye is within 1% of its distance from, where |c| - r would lose its precision. Both the test
// and the marks ask it.
bool hiz_holds(float len, float r) {
  float gap = len - r;
  return gap >= 0.01 * len && finite(gap);
}

// The mark a sphere's nearest point (|c| - r away, |c| = len) must lie beyond to be hidden: less a
// 1e-4 relative margin, far wider than the few ulps of rounding in the entry distances. One
// function for every test, so that each finds the same depth.
uint hiz_nearest(float len, float r) { return floatBitsToUint((len - r) * (1.0 - 1.0e-4)); }

// The farthest mark of block `block` among its tiles in [first, last], the tiles of a box the
// block overlaps (so its tile column 0 is never past `last`, nor column 1 before `first`).
uint farthest_mark(uvec2 block, uvec2 first, uvec2 last) {
  uvec4 marks = HizBlocks(pc.params.hiz).b[block.y * pc.params.hiz_blocks_x + block.x];
  uvec2 tile = block * 2u;
  bvec2 col = bvec2(tile.x >= first.x, tile.x + 1u <= last.x);
  bvec2 row = bvec2(tile.y >= first.y, tile.y + 1u <= last.y);
  bvec4 in_box = bvec4(col.x && row.x, col.y && row.x, col.x && row.y, col.y && row.y);
  uvec4 kept = mix(uvec4(0u), marks, in_box);
  return max(max(kept.x, kept.y), max(kept.z, kept.w));
}

// Occlusion culling (kOcclusionCulled): whether the sphere (centre c in camera space, radius r,
// pixel box `box`) lies entirely beyond the mark of every hiz tile its box touches, so that it
// cannot win any pixel. Its nearest point is |c| - r away; every entry distance ray_sphere_entry
// computes is at least that, less rounding of a few ulps, and hiz_nearest's margin is far wider.
// Spheres the hiz does not hold (hiz_holds) and boxes over more than 3 x 3 blocks are drawn as
// they are.
bool occluded(vec3 c, float r, ivec4 box) {
  float len = length(c);
  if (!hiz_holds(len, r)) return false;
  uint nearest = hiz_nearest(len, r);
  uvec2 first = uvec2(box.xy) / kHizTileSide, last = uvec2(box.zw) / kHizTileSide;
  uvec2 top_left = first >> 1u, bottom_right = last >> 1u, span = bottom_right - top_left;
  if (any(greaterThan(span, uvec2(2u)))) return false;
#ifdef VKI_HIZ_TEST_UNROLLED
  // The culling pass (rasterize_occluded_list.comp), where nearly every box is hidden and a
  // subgroup mostly holds boxes over 2 and over 3 blocks: one unrolled run over the 3 x 3 blocks,
  // each loaded only where the box reaches it, costs the subgroup less than running both paths
  // below (the pass 7% faster on an H200; docs/performance.md). The list's pass, where most are
  // drawn, gains more by the loop's early return; a CPU device's lanes run both paths anyway.
  uint farthest = 0u;
  [[unroll]] for (uint k = 0u; k < 9u; ++k) {
    uvec2 o = uvec2(k % 3u, k / 3u);
    if (all(lessThanEqual(o, span)))
      farthest = max(farthest, farthest_mark(top_left + o, first, last));
  }
  return farthest < nearest;
#else
  // Most boxes lie within 2 x 2 blocks: their four loads go out together.
  if (all(lessThanEqual(span, uvec2(1u)))) {
    uint farthest = max(max(farthest_mark(top_left, first, last),
                            farthest_mark(uvec2(bottom_right.x, top_left.y), first, last)),
                        max(farthest_mark(uvec2(top_left.x, bottom_right.y), first, last),
                            farthest_mark(bottom_right, first, last)));
    return farthest < nearest;
  }
  for (uint k = 0u; k < 9u; ++k)
    if (farthest_mark(top_left + min(uvec2(k % 3u, k / 3u), span), first, last) >= nearest)
      return false;
  return true;
#endif
}

// The culling pass's first test (rasterize_occluded_list.comp), before the sphere's box: whether
// the farthest mark over the 3 x 3 or 5 x 5 tiles around the tile of its centre's projection
// (written by hiz_dilate.comp after the first marks, in 16 bits) hides the sphere (centre c in
// camera space, radius r). Every point of its silhouette lies within r |c| / (c.z (c.z - r)) of
// that projection (tan units: the cross product of c with a unit vector is at most |c|, and each
// point of the sphere is at least c.z - r deep), so the pixels whose centres it may cover lie in
// the window of 2h + 1 tiles of kHizTileSide = 2 pixels when that reach is below 2h + 0.5 pixels:
// one division and one load or two (the coarse word first, below), where the box takes its
// tangents and up to nine. It hides only what occluded() would hide against the chunk's later
// marks (which only decrease), so no count changes: the same nearest depth, a box of at most 9
// pixels each way (3 blocks, as occluded() takes), and only spheres in front of the eye, held by
// the hiz, no splat, not large, and sure to cover a pixel centre (a disk of radius 0.99 r / |c|
// about the projection lies in the silhouette, as mark_occluder says, so the box is not empty). The
// rest go to occluded().
bool dilated_hidden(vec3 c, float r) {
  RasterParams p = pc.params;
  float len = length(c);  // as occluded() has it, so that the nearest depths are the same
  if (p.occlusion_pass != kOcclusionCulled || !hiz_holds(len, r) || !(c.z > r) || splat_rule(c, r))
    return false;
  float q = p.pixels_per_tan / (c.z * (c.z - r));  // 0 where c.z (c.z - r) overflows
  vec2 size = vec2(p.width, p.height);
  vec2 centre = 0.5 * size + vec2(c.x, -c.y) * ((c.z - r) * q);  // image coordinates
  // A margin for rounding, far wider than the few ulps of the box's and this reach's.
  float reach = r * len * q * 1.001 + 0.05;
  bool decided = q > 0.0 && finite(q) && 0.99 * r * p.pixels_per_tan >= 0.75 * len && reach < 4.5 &&
                 (2.0 * reach + 1.0) * (2.0 * reach + 1.0) <= float(p.large_threshold) &&
                 all(greaterThanEqual(centre, vec2(0.0))) && all(lessThan(centre, size));
  if (!decided) return false;
  // The marks' top 16 bits (hiz_dilate.comp): the nearest depth's top bits beyond them lie
  // beyond the marks, as the bits of positive floats order as the floats do.
  uint nearest = hiz_nearest(len, r) >> 16u;
  uvec2 tiles = hiz_tiles(), tile = uvec2(centre) / kHizTileSide;
  HizMarks hiz = HizMarks(p.hiz);
  // First the farthest 5 x 5 word of the centre's coarse square: in random order the words are
  // read at random, one sector of the cache each, and the coarse words are few enough to stay
  // near each SM. Beyond it, the sphere is beyond its own word too: the same spheres are hidden.
  if (kCoarseWords && hiz.v[coarse_word(tile)] < nearest) return true;
  uint word = hiz.v[tiles.x * tiles.y + hiz_word(tile)];
  uint farthest = reach < 2.5 ? word & 0xffffu : word >> 16u;
  return farthest < nearest;
}

// Marks the hiz tiles that the sphere (centre c in camera space, radius r; drawn exactly, not a
// splat) surely covers with |c|: each tile whose pixel centres all lie in a disk its silhouette
// contains, so that the ray through any of them enters it no farther than that.
void mark_occluder(vec3 c, float r) {
  RasterParams p = pc.params;
  float len = length(c);
  // In front of the eye, and not near it.
  if (!hiz_holds(len, r) || c.z <= r) return;
  // An image-plane point (tan units) within s of the centre's projection sees the centre within
  // asin(s) of the ray to it, so the disk of radius 0.99 r / |c| lies inside the silhouette: its
  // rays pass within 0.99 r of the centre. The 1% is far wider than the rounding of the
  // renderer's hit test (ray_sphere_entry) or of the disk's pixel coordinates here, which take
  // pixels_per_tan (square pixels) for the divisions by tan_x and tan_y, where the culling pass
  // is bound by issuing instructions (docs/performance.md).
  vec2 size = vec2(p.width, p.height);
  float radius = 0.99 * r / len * p.pixels_per_tan;
  vec2 centre = 0.5 * size - 0.5 + vec2(c.x, -c.y) * (p.pixels_per_tan / c.z);  // pixel centres
  if (!finite(centre.x) || !finite(centre.y)) return;
  // The tiles of whole pixels that the disk's box holds (clamped as floats: a centre far off
  // the image has no int); of a big disk only the 16 x 16 around its centre (32 x 32 pixels), so
  // that one thread's loop stays short.
  const float side = float(kHizTileSide);
  vec2 whole = floor(size / side) - 1.0;  // the last tile of whole pixels
  vec2 mid = floor(clamp(centre / side, vec2(-16.0), whole + 16.0));
  ivec2 first = ivec2(min(max(ceil((centre - radius) / side), max(mid - 7.0, 0.0)), whole + 1.0));
  ivec2 last = ivec2(
      max(min(floor((centre + radius - (side - 1.0)) / side), min(mid + 8.0, whole)), vec2(-1.0)));
  uint mark = floatBitsToUint(len * (1.0 + 1.0e-4));
  for (int ty = first.y; ty <= last.y; ++ty) {
    for (int tx = first.x; tx <= last.x; ++tx) {
      vec2 near = vec2(tx, ty) * side, far = near + (side - 1.0);
      vec2 d = max(abs(near - centre), abs(far - centre));
      if (dot(d, d) <= radius * radius) lower_tile(uvec2(tx, ty), mark);
    }
  }
}

// The first marks' sample (occluders.comp): marks the hiz with `sphere` where it is
// valid and drawn exactly (a splat covers one pixel at most, and no tile surely).
void mark_sphere(vec4 sphere) {
  if (!sphere_valid(sphere)) return;
  vec3 c = camera_center(sphere);
  if (!splat_rule(c, sphere.w)) mark_occluder(c, sphere.w);
}

#endif
