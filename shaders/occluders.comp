#version 460
// Occlusion culling, its first pass (raster_params.glsl): every particle as an occluder. A sphere
// marks each hiz tile whose pixel centres all lie in a disk that its silhouette contains with
// |c|, its centre's distance: the ray through any of them enters it no farther than that, so the
// tile's farthest key at the end of the frame is at most the least mark it received. The particles
// are read in input order whatever order pass 1 takes: the marks do not depend on it.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/raster.glsl"

// True on CPU devices: lavapipe (Mesa 22.3, LLVM 15) leaves memory unchanged by a 32-bit atomicMin
// through a buffer reference, so the marks go in by compare-and-swap there. GPUs take atomicMin,
// which an H100 measured 1.11x faster for this pass in input order, and more where neighbouring
// threads mark the same tiles (docs/performance.md). Id 4: raster.glsl has 0 and 1.
layout(constant_id = 4) const bool kMarksBySwap = false;

// Lowers hiz tile `tile` to `mark`, unless it is as low already.
void lower_tile(Hiz hiz, uint tile, uint mark) {
  uint seen = hiz.v[tile];
  if (!kMarksBySwap) {
    if (mark < seen) atomicMin(hiz.v[tile], mark);
    return;
  }
  while (mark < seen) {
    uint was = atomicCompSwap(hiz.v[tile], seen, mark);
    if (was == seen) return;
    seen = was;
  }
}

void main() {
  RasterParams p = pc.params;
  uint index =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  if (index >= p.count) return;
  vec4 sphere = Spheres(p.spheres).s[index];
  if (!sphere_valid(sphere)) return;
  vec3 c = camera_center(sphere);
  float len = length(c), r = sphere.w;
  // In front of the eye, not near it (as occluded() asks), and not a splat (one pixel).
  if (!(len - r >= 0.01 * len) || !finite(len) || c.z <= r || splat_rule(c, r)) return;
  // An image-plane point (tan units) within s of the centre's projection sees the centre within
  // asin(s) of the ray to it, so the disk of radius 0.99 r / |c| lies inside the silhouette: its
  // rays pass within 0.99 r of the centre. The 1% is far wider than the rounding of the
  // renderer's hit test (ray_sphere_entry) or of the disk's pixel coordinates here.
  vec2 size = vec2(p.width, p.height);
  vec2 per_tan = size / (2.0 * vec2(p.tan_x, p.tan_y));
  float radius = 0.99 * r / len * min(per_tan.x, per_tan.y);
  vec2 centre = image_point(c) - 0.5;  // in pixel-centre units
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
  Hiz hiz = Hiz(p.hiz);
  for (int ty = first.y; ty <= last.y; ++ty) {
    for (int tx = first.x; tx <= last.x; ++tx) {
      vec2 near = vec2(tx, ty) * side, far = near + (side - 1.0);
      vec2 d = max(abs(near - centre), abs(far - centre));
      if (dot(d, d) <= radius * radius) lower_tile(hiz, uint(ty) * p.hiz_tiles_x + uint(tx), mark);
    }
  }
}
