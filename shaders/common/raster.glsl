// The per-particle and per-pixel work of the compute rasterizer, shared by the small-footprint
// pass (one thread per particle) and the large-footprint pass (tiles of a footprint spread over
// workgroups).
// A pixel is covered iff the ray through its center enters the sphere at a distance > 0 from
// the eye; its key is (float bits of that distance) << 32 | payload, combined with atomicMin.
#ifndef VKI_RASTER_GLSL
#define VKI_RASTER_GLSL

#extension GL_EXT_buffer_reference : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

#include "raster_params.glsl"
#include "shading.glsl"

layout(buffer_reference, scalar, buffer_reference_align = 16) readonly buffer Spheres { vec4 s[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer Scalars { float v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) readonly buffer Ids { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 8) buffer Keys { uint64_t k[]; };
// The occluder history (RasterOptions::occluder_history): the particle each pixel of a hiz tile
// showed in the last colour frame (~0u: none), a tile's four pixels together, x fastest; the
// tiles in hiz_tiles() order: written a word a pixel (History), read a tile at a time
// (HistoryTile).
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer History { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer HistoryTile { uvec4 seen; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer Order { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer BinOf { uint v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer ScreenBins {
  uint count[kScreenBins];   // particles per bin
  uint cursor[kScreenBins];  // next free slot of each bin in Order (from bin_scan.comp)
};
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BinSegments {
  uint count;  // segments, written by bin_scan.comp
  uint pad[3];
  uvec4 item[];  // (bin, its first slot in Order, particles, 0)
};
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer LargeList {
  uint count;
  uint index[];
};
layout(buffer_reference, scalar, buffer_reference_align = 8) buffer LargeTiles {
  uint count;  // items requested; those beyond large_tile_capacity went to LargeList instead
  uint pad;
  uvec2 item[];  // (particle index, first tile of the footprint in row-major tile order)
};
// The particle index of a LargeTiles slot that holds no item: the slots below the capacity of
// the footprint whose items run past it (draw_footprint), which pass 2 must skip.
const uint kNoLargeItem = 0xffffffffu;

// Tiles across a footprint box, and in it.
uvec2 footprint_tiles(ivec4 box) {
  return uvec2((uint(box.z - box.x) + kTileSide) / kTileSide,
               (uint(box.w - box.y) + kTileSide) / kTileSide);
}

layout(push_constant, scalar) uniform Push {
  RasterParams params;
#ifdef VKI_PUSH_GROUP_BASE
  uint group_base;   // a pass dispatched in parts: the part's first workgroup
  uint group_count;  // and its workgroups (a grid may hold more)
#endif
}
pc;

// Row j of the key image, addressed on its own so that images of more than 2^32 pixels index
// correctly.
Keys key_row(uint j) { return Keys(pc.params.keys + (uint64_t(j) * pc.params.width) * 8ul); }

// The frame's RasterParams of the chunk that holds frame particle `particle` (first_index +
// index): pc.params is the first chunk's, the others follow it; the last where none holds it.
RasterParams chunk_of(uint particle) {
  RasterParams q = pc.params;
  for (uint k = 1u; k < pc.params.chunks && particle - q.first_index >= q.count; ++k)
    q = RasterParams(uint64_t(pc.params) + uint64_t(k) * kRasterParamsBytes);
  return q;
}

// The counter slot `n` (any number: it is reduced modulo kCounterSlots).
RasterCounters counter_slot(uint n) {
  return RasterCounters(pc.params.counters +
                        uint64_t(n % kCounterSlots) * uint64_t(kRasterCountersBytes));
}

bool finite(float x) { return (floatBitsToUint(x) & 0x7f800000u) != 0x7f800000u; }

// What the renderers draw; the rest is skipped and counted.
bool sphere_valid(vec4 s) {
  return finite(s.x) && finite(s.y) && finite(s.z) && finite(s.w) && s.w > 0.0;
}

// The sphere's center in camera space (x right, y up, z forward).
vec3 camera_center(vec4 sphere) {
  RasterParams p = pc.params;
  vec3 rel = sphere.xyz - p.origin;
  return vec3(dot(rel, p.right), dot(rel, p.up), dot(rel, p.forward));
}

// The sphere's center in camera space and its pixel bounding box (i0, j0, i1, j1), inclusive.
// Returns false when no pixel center can hit it.
bool sphere_footprint(vec4 sphere, out vec3 c, out ivec4 box) {
  RasterParams p = pc.params;
  c = camera_center(sphere);
  float r = sphere.w;
  box = ivec4(0, 0, -1, -1);
  // Behind the eye, or containing it (seen from inside, a sphere shows no front surface).
  if (c.z + r <= 0.0 || dot(c, c) <= r * r) return false;
  vec2 lo = vec2(-1.0e30), hi = vec2(1.0e30);
  if (c.z > r) {
    // Tangent lines from the eye in the xz and yz planes bound the projection exactly; a
    // denominator rounded to <= 0 (a tangent near 90 degrees off axis) leaves that side open.
    vec2 cxy = c.xy;
    vec2 t = sqrt(max(cxy * cxy + c.z * c.z - r * r, vec2(0.0)));
    vec2 d_lo = c.z * t + cxy * r, d_hi = c.z * t - cxy * r;
    vec2 n_lo = cxy * t - r * c.z, n_hi = cxy * t + r * c.z;
    lo = vec2(d_lo.x > 0.0 ? n_lo.x / d_lo.x : -1.0e30, d_lo.y > 0.0 ? n_lo.y / d_lo.y : -1.0e30);
    hi = vec2(d_hi.x > 0.0 ? n_hi.x / d_hi.x : 1.0e30, d_hi.y > 0.0 ? n_hi.y / d_hi.y : 1.0e30);
  }
  // Image-plane coordinates to pixel-center units; a small margin absorbs rounding, since every
  // pixel in the box is tested exactly anyway.
  const float margin = 0.02;
  vec2 size = vec2(p.width, p.height);
  float x0 = (lo.x / p.tan_x + 1.0) * 0.5 * size.x - 0.5 - margin;
  float x1 = (hi.x / p.tan_x + 1.0) * 0.5 * size.x - 0.5 + margin;
  float y0 = (1.0 - hi.y / p.tan_y) * 0.5 * size.y - 0.5 - margin;
  float y1 = (1.0 - lo.y / p.tan_y) * 0.5 * size.y - 0.5 + margin;
  x0 = clamp(ceil(x0), 0.0, size.x);
  y0 = clamp(ceil(y0), 0.0, size.y);
  x1 = clamp(floor(x1), -1.0, size.x - 1.0);
  y1 = clamp(floor(y1), -1.0, size.y - 1.0);
  box = ivec4(int(x0), int(y0), int(x1), int(y1));
  return box.x <= box.z && box.y <= box.w;
}

// Where camera-space point c (in front of the eye) projects, in image coordinates: pixel (i, j)
// spans [i, i + 1) x [j, j + 1), the convention of pixel_ray.
vec2 image_point(vec3 c) {
  RasterParams p = pc.params;
  return vec2((c.x / (c.z * p.tan_x) + 1.0) * 0.5 * float(p.width),
              (1.0 - c.y / (c.z * p.tan_y)) * 0.5 * float(p.height));
}

// The screen bin (bins_x x bins_y, each bin_width x bin_height pixels) holding image point
// `pixel`, clamped to the image's; clamped again as integers, since a NaN (overflowing
// coordinates) converts to an unknown uint.
uint pixel_bin(vec2 pixel) {
  RasterParams p = pc.params;
  uvec2 last = uvec2(p.bins_x, p.bins_y) - 1u;
  vec2 bin = clamp(pixel / vec2(p.bin_width, p.bin_height), vec2(0.0), vec2(last));
  return min(uint(bin.y), last.y) * p.bins_x + min(uint(bin.x), last.x);
}

// The unit ray through the center of pixel (i, j), in camera space.
vec3 pixel_ray(int i, int j) {
  RasterParams p = pc.params;
  // The image-plane point in tan units, by one multiply an axis: the pixel's offset from the
  // image's centre over pixels_per_tan (square pixels), whose reciprocal is the same for every
  // pixel of a footprint's loop, where two divisions a pixel cost instructions.
  vec2 at = (vec2(i, j) + 0.5 - 0.5 * vec2(p.width, p.height)) * (1.0 / p.pixels_per_tan);
  return normalize(vec3(at.x, -at.y, 1.0));
}

// Distance along unit ray d to where it enters the sphere (c, r), or -1 if it misses or enters
// behind the eye. Uses the perpendicular-offset form, stable for small spheres far away.
float ray_sphere_entry(vec3 d, vec3 c, float r) {
  float b = dot(c, d);
  vec3 perpendicular = c - b * d;
  float disc = r * r - dot(perpendicular, perpendicular);
  if (disc < 0.0 || b <= 0.0) return -1.0;
  float len = length(c);
  float outside = (len - r) * (len + r);  // |c|^2 - r^2 without cancellation
  if (outside <= 0.0) return -1.0;
  return outside / (b + sqrt(disc));
}

#ifdef VKI_SHARED_TILE
// rasterize_tiles.comp: the keys of this workgroup's screen bin, in shared memory. Pixels of the
// bin are min-combined there and merged into the key image once at the end; the few pixels of
// its spheres that fall outside the bin go to the key image directly.
shared uint64_t tile_keys[kBinTilePixels];
ivec2 tile_origin;  // the bin's top-left pixel; the bin is bin_width x bin_height pixels

// The slot of pixel (i, j) in tile_keys, or -1 outside the bin.
int tile_slot(int i, int j) {
  ivec2 at = ivec2(i, j) - tile_origin;
  ivec2 size = ivec2(pc.params.bin_width, pc.params.bin_height);
  return all(greaterThanEqual(at, ivec2(0))) && all(lessThan(at, size)) ? at.y * size.x + at.x : -1;
}
#endif

// The RGBA8 payload of particle `index` of the chunk `q` describes, seen at distance t along unit
// ray d (c: its center in camera space, r: its radius). A splat is lit as if facing the eye; a
// sphere by its surface normal where it is resolvable. Camera and style come from pc.params.
uint shaded_payload(RasterParams q, uint index, float t, vec3 d, vec3 c, float r, bool splat) {
  RasterParams p = pc.params;
  uint global = q.ids != 0ul ? Ids(q.ids).v[index] : q.first_index + index;
  float s = q.scalars != 0ul ? Scalars(q.scalars).v[index] : 0.0;
  vec3 base = base_color(p.color_by, p.uniform_rgba, global, s, p.scalar_min, p.scalar_inv_range);
  vec3 offset = t * d - c;
  float len = length(offset);
  vec3 normal = !splat && len > 0.0 && normal_resolvable(r, length(c)) ? offset / len : -d;
  return pack_rgba8(shade(p.shading, base, normal, d));
}

// False in the pipelines of frames shaded afterwards (shade.comp), which leaves the shading out
// of pass 1: on a CPU device (lavapipe) the code of a branch costs whether it is taken or not.
layout(constant_id = 0) const bool kPass1Shades = true;
// False: every covered pixel goes straight to its atomicMin, with no read of the key before it
// (RasterOptions::early_depth_test; the image is the same either way).
layout(constant_id = 1) const bool kEarlyDepthTest = true;

// The payload of particle `index`'s key, seen at distance t along unit ray d: its RGBA8 shaded
// here, its ID, or its index, shaded afterwards once per pixel (shade.comp).
uint key_payload(float t, vec3 d, vec3 c, float r, bool splat, uint index) {
  RasterParams p = pc.params;
  uint payload = p.first_index + index;
  if (p.payload == kPayloadId && p.ids != 0ul) payload = Ids(p.ids).v[index];
  if (kPass1Shades && p.payload == kPayloadColor)
    payload = shaded_payload(p, index, t, d, c, r, splat);
  return payload;
}

// Min-combines the key of particle `index` seen at distance t along unit ray d into pixel (i, j).
void write_key(int i, int j, float t, vec3 d, vec3 c, float r, bool splat, uint index) {
  RasterParams p = pc.params;
  Keys row = key_row(uint(j));
  uint pixel = uint(i);
  uint64_t depth = uint64_t(floatBitsToUint(t)) << 32;
  // Early depth test before shading: keys only decrease, so a stale read costs at most an
  // unneeded atomic, never a wrong pixel.
#ifdef VKI_SHARED_TILE
  int local = tile_slot(i, j);
  if (kEarlyDepthTest && depth > (local >= 0 ? tile_keys[local] : row.k[pixel])) return;
#else
  if (kEarlyDepthTest && depth > row.k[pixel]) return;
#endif
  uint64_t key = depth | key_payload(t, d, c, r, splat, index);
#ifdef VKI_SHARED_TILE
  // No second plain read here: shared atomics are cheap, and a read racing them need not see
  // all 64 bits of one value (the depth test above is safe either way: depths only decrease).
  if (local >= 0) {
    atomicMin(tile_keys[local], key);
    return;
  }
#endif
  if (!kEarlyDepthTest || key < row.k[pixel]) atomicMin(row.k[pixel], key);
}

// The key of pixel (i, j) now, for write_key_read_ahead: in the workgroup's shared tile where it
// has one, else in the image.
uint64_t read_key(int i, int j) {
#ifdef VKI_SHARED_TILE
  int local = tile_slot(i, j);
  if (local >= 0) return tile_keys[local];
#endif
  return key_row(uint(j)).k[uint(i)];
}

// write_key for a thread that read the pixel's key ahead (`seen`, from read_key; all ones
// without the early depth test), among other pixels' reads (draw_footprint), instead of just
// before: the tests are against `seen` alone, which can only be staler, never wrong. write_key
// stays apart, with its second read: routed through here, one pixel at a time, it measured
// 1.15x slower on an H200 (docs/performance.md, "Keys read ahead").
void write_key_read_ahead(int i, int j, float t, vec3 d, vec3 c, float r, uint index,
                          uint64_t seen) {
  uint64_t depth = uint64_t(floatBitsToUint(t)) << 32;
  if (kEarlyDepthTest && depth > seen) return;
  uint64_t key = depth | key_payload(t, d, c, r, false, index);
  if (kEarlyDepthTest && key >= seen) return;
#ifdef VKI_SHARED_TILE
  int local = tile_slot(i, j);
  if (local >= 0) {
    atomicMin(tile_keys[local], key);
    return;
  }
#endif
  atomicMin(key_row(uint(j)).k[uint(i)], key);
}

void raster_pixel(int i, int j, vec3 c, float r, uint index) {
  vec3 d = pixel_ray(i, j);
  float t = ray_sphere_entry(d, c, r);
  if (t > 0.0) write_key(i, j, t, d, c, r, false, index);
}

// The splat rule: fast quality, the sphere (center c in camera space, radius r) entirely in
// front of the eye and of projected radius below splat_below pixels. Also how shade.comp knows
// a splat's pixel.
bool splat_rule(vec3 c, float r) {
  RasterParams p = pc.params;
  return p.splat_below > 0.0 && c.z > r && r * p.pixels_per_tan < p.splat_below * c.z;
}

// Draws a sphere that the splat rule takes as its one splat pixel. Returns false (draw it
// exactly) otherwise; true once handled, which includes a center projecting outside the image
// (then nothing is drawn).
bool splat(vec3 c, float r, uint index, out bool drawn) {
  RasterParams p = pc.params;
  drawn = false;
  if (!splat_rule(c, r)) return false;
  // The pixel that contains the projected center.
  vec2 at = image_point(c);
  float x = at.x, y = at.y;
  if (!(x >= 0.0 && x < float(p.width) && y >= 0.0 && y < float(p.height))) return true;
  drawn = true;
  write_key(int(x), int(y), length(c), normalize(c), c, r, true, index);
  return true;
}

#endif
