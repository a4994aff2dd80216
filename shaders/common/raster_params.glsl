// The frame parameters of the compute rasterizer, one layout for the shaders (a buffer reached
// by device address, scalar layout) and the host (a plain C++ struct of the same fields).
#ifndef VKI_RASTER_PARAMS_GLSL
#define VKI_RASTER_PARAMS_GLSL
#include "shared.glsl"

#ifdef __cplusplus
VKI_SHARED_BEGIN
struct RasterParams {
#else
layout(buffer_reference, scalar, buffer_reference_align = 8) readonly buffer RasterParams {
#endif
  uint64_t spheres;      // vec4 per particle: x, y, z relative to `origin`, radius
  uint64_t scalars;      // float per particle, or 0
  uint64_t ids;          // uint global index per particle, or 0 (then the index itself)
  uint64_t keys;         // uint64 per pixel, row-major, row 0 at the top
  uint64_t large_tiles;  // LargeTiles: (particle, first tile) items for the large-footprint pass
  uint64_t large_list;   // LargeList: whole particles for the large pass when large_tiles is full
  uint64_t counters;     // RasterCounters
  uint64_t order;        // uint particle index per thread of pass 1 (screen-binned order), or 0
  uint64_t bins;         // ScreenBins of the binning passes, or 0
  vec3 origin;           // subtracted from positions first (zero when the host rebased them)
  float tan_x;           // half-width of the image plane at distance 1
  vec3 right;            // camera basis in the particles' frame
  float tan_y;           // half-height of the image plane at distance 1
  vec3 up;
  uint width;
  vec3 forward;
  uint height;
  uint count;     // particles
  uint payload;   // kPayload*
  uint shading;   // kShading*
  uint color_by;  // kColor*
  uint uniform_rgba;
  float scalar_min;
  float scalar_inv_range;
  uint large_threshold;      // footprints of more pixels than this go to the large pass
  uint large_tile_capacity;  // items large_tiles holds
  float splat_below;         // fast quality: spheres of a smaller projected radius (pixels)
                             // become one-pixel splats; 0 renders every sphere exactly
  float pixels_per_tan;      // height / (2 tan_y): projected size in pixels at distance 1
  uint bin_width;            // pixels across one screen bin (bins_x across the image)
  uint bin_height;
  uint bins_x;               // screen bins across the image
  uint first_index;          // the particle index of this chunk's first sphere (its ID when
                             // `ids` is 0): buffers of more particles than one allocation holds
                             // are rendered chunk by chunk
  uint64_t bin_of;           // uint screen bin per particle (binning passes), or 0
  uint64_t segments;         // BinSegments: pass 1 in shared key tiles (rasterize_tiles.comp), or 0
  uint bins_y;               // screen bins down the image; bins_x * bins_y <= kScreenBins
  uint chunks;               // RasterParams in this frame, one per chunk, kRasterParamsBytes apart
  uint occlusion_pass;       // kOcclusion*: whether pass 1 culls behind the hiz marks
  uint hiz_blocks_x;         // hiz blocks across the image
  uint64_t hiz;              // uvec4 per hiz block (common/hiz.glsl): its tiles' least
                             // marks, or 0
  uint64_t survivors;        // Survivors (survivor_list.glsl) of occlusion culling on GPUs, or 0
  uint64_t survivor_bin_of;  // uint screen bin per survivor slot, stored with it, or 0 (unbinned)
  uint64_t history;  // occluder history (occluder_history.comp): uint particle per hiz tile, or 0
};
const uint kRasterParamsBytes = 264u;

// Occlusion culling (common/hiz.glsl): spheres mark the kHizTileSide x kHizTileSide pixel tiles
// (the hiz) that their silhouettes cover with an upper bound of their depth there, each tile
// keeping its least mark: the farthest its keys can be once the frame is drawn. Pass 1 drops
// every sphere whose nearest point lies beyond the marks of all the tiles its box touches: keys
// only decrease, so it cannot win a pixel (the image is the same bit for bit), and its own marks
// would have lowered none, lying beyond those that dropped it. Marks cull far more than the keys
// of a drawn sample did, and cost no pixel tests (docs/performance.md). The spheres it keeps
// (the survivors) are drawn in one of two ways, so that dropped ones do not leave lanes idle
// beside drawing ones. On a CPU device occluders.comp first marks every particle, and
// rasterize_occluded.comp gathers each workgroup's survivors in shared memory for its first
// threads to draw. On a GPU, whose idle subgroups would leave too few to hide the key reads'
// latency, occluders.comp marks a sample, hiz_dilate.comp dilates those marks for the first test
// of rasterize_occluded_list.comp, which marks each sphere it keeps and lists it, and
// rasterize_survivors.comp tests the list again, now against every mark of the chunk, and draws it
// with every subgroup full; where the key image exceeds the cache, after the binning passes sorted
// the list into screen bins (common/screen_bins.glsl). Marking as pass 1 goes reads the spheres
// once where marking every particle first read them twice.
const uint kOcclusionAll = 0u;     // every slot, no culling
const uint kOcclusionCulled = 1u;  // every slot, dropped where hidden behind the hiz marks
const uint kHizTileSide = 2u;
const uint kHizBlockSide = 2u * kHizTileSide;  // 2 x 2 tiles, one uvec4
// The coarse words of hiz_dilate.comp: one a square of kCoarseTiles x kCoarseTiles hiz tiles.
const uint kCoarseTiles = 16u;
const uint kMarkedRun = 8u;  // consecutive particles occluders.comp marks: 128 bytes of spheres

// Counters the passes accumulate, read back for the frame statistics: kCounterSlots copies that
// the host sums, so that millions of threads do not serialize on one address.
#ifdef __cplusplus
struct RasterCounters {
#else
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer RasterCounters {
#endif
  uint skipped;   // non-finite position or radius not positive and finite
  uint culled;    // behind the eye, containing the eye, or outside the image
  uint large;     // footprints sent to the large pass
  uint splats;    // drawn as one-pixel splats (fast quality)
  uint occluded;  // in view, behind the hiz marks of occlusion culling (kOcclusionCulled)
  uint pad[3];
};
const uint kRasterCountersBytes = 32u;

// The large pass works in tiles of kTileSide x kTileSide pixels (one pixel per thread of its
// 256-thread workgroup), kTilesPerItem tiles of one footprint per work item.
const uint kTileSide = 16u;
const uint kTilesPerItem = 16u;

const uint kCounterSlots = 64u;

// Screen-binned order (screen_bins.glsl): up to kScreenBins bins over the image (at most
// kMaxScreenBinsX x kMaxScreenBinsX when square), bin_group_items per 256-thread workgroup.
const uint kMaxScreenBinsX = 64u;
const uint kScreenBins = kMaxScreenBinsX * kMaxScreenBinsX;  // the most bins, and the buffers' size

// Items (particles, or survivors) per workgroup of the binning passes: enough workgroups to fill
// a big GPU (kBinGroups), each of kLeastBinGroupItems to kMostBinGroupItems items, so that the
// shared tallies save the most global atomics where there are most items (of 4096 bins, 4096
// random particles touch ~2600 and 16384 touch ~4000: 2.6x fewer global atomics an item). The
// shaders work it out from the count they bin, which for the survivor list only the GPU knows.
const uint kBinGroups = 2048u;
const uint kLeastBinGroupItems = 1024u;
const uint kMostBinGroupItems = 16384u;
VKI_FN uint bin_group_items(uint items) {
  uint wanted = items / kBinGroups + (items % kBinGroups != 0u ? 1u : 0u);
  return clamp((wanted + 255u) / 256u * 256u, kLeastBinGroupItems, kMostBinGroupItems);
}

// Shared key tiles (rasterize_tiles.comp): bins of kBinTileSide x kBinTileSide pixels, whose keys
// (32 KiB) a workgroup holds in shared memory while it draws up to kSegmentParticles of the
// bin's particles.
const uint kBinTileSide = 64u;
const uint kBinTilePixels = kBinTileSide * kBinTileSide;
const uint kSegmentParticles = 8192u;

// What pass 1 writes below a key's depth: RGBA8 (shaded there), the particle's global ID, or
// its index in the frame's particles (first_index + index), shaded by shade.comp afterwards.
const uint kPayloadColor = 0u;
const uint kPayloadId = 1u;
const uint kPayloadIndex = 2u;

#ifdef __cplusplus
VKI_SHARED_END
#endif

#endif
