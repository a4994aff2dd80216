// The compute renderer's choices (RasterOptions) and the flags that name them. Each `auto`
// stands for the measured default its comment gives (docs/performance.md).
#pragma once

#include <cstdint>
#include <string>

namespace vki {

// Which pipeline draws the spheres; both give the same key image (render/graphics_sphere_pass.hpp).
enum class Renderer { Compute, Graphics };
Renderer parse_renderer(const std::string& text);  // `--renderer compute|graphics`

// Whether the compute renderer's pass 1 reads the particles in screen-binned order
// (shaders/common/screen_bins.glsl). Auto: when the key image exceeds kAutoBinnedKeyBytes, past
// which scattered key accesses miss the GPU's cache, and the frame is not occlusion culled
// (measured, docs/performance.md).
enum class ScreenBins { Auto, On, Off };
ScreenBins parse_screen_bins(const std::string& text);  // `--screen-bins auto|on|off`
constexpr uint64_t kAutoBinnedKeyBytes = uint64_t{32} << 20;

enum class SharedTiles { Auto, On, Off };
SharedTiles parse_shared_tiles(const std::string& text);  // `--shared-tiles auto|on|off`

// Whether pass 1 writes index keys that a pass over the image then shades, once per pixel
// (shaders/shade.comp), instead of shading every fragment that passes the early depth test.
// Auto: on (measured faster on lavapipe, where a shader's branches cost whether taken or not,
// and on the H100, where pass 1 without the shading code runs faster: docs/performance.md).
enum class DeferredShading { Auto, On, Off };
DeferredShading parse_deferred_shading(const std::string& text);  // `--deferred-shading`

// Whether particles mark the tiles they cover and pass 1 skips every sphere behind the marks
// (occlusion culling, shaders/common/raster_params.glsl). Never with shared tiles or the
// graphics renderer. Auto: on CPU devices (workgroup survivors) in frames of at least
// kAutoOcclusionCpuParticlesPerPixel particles a pixel (lavapipe at 1024²: 1.3x faster at 0.14,
// even at 0.05, 1.1x slower at 0.01); on GPUs (the survivor list) from
// kAutoOcclusionParticlesPerPixel where the key image also exceeds kAutoBinnedKeyBytes (an H100
// drew 100M @4096² in 4.5 ms culled, 12.8 unculled in an earlier call), since at 6M @1024²,
// whose keys stay in cache, it is 1.07x slower (docs/performance.md).
enum class OcclusionCulling { Auto, On, Off };
OcclusionCulling parse_occlusion_culling(const std::string& text);  // `--occlusion-culling`
constexpr double kAutoOcclusionParticlesPerPixel = 0.5, kAutoOcclusionCpuParticlesPerPixel = 0.1;

// How occlusion culling draws the spheres it keeps (raster_params.glsl): gathered per workgroup
// (rasterize_occluded.comp) or listed for a pass of their own (rasterize_occluded_list.comp and
// rasterize_survivors.comp), drawn in the order listed or, binned, sorted into screen bins
// first (common/screen_bins.glsl). Auto: gathered on a CPU device; on GPUs listed, and binned
// where the key image exceeds kAutoBinnedKeyBytes (docs/performance.md).
enum class OcclusionSurvivors { Auto, Workgroup, List, Binned };
// Whether pass 1 tests kBatchedPixels pixels of a footprint, and reads their keys, before it
// updates the first (shaders/common/draw_particle.glsl), so that a thread waits on memory once a
// batch instead of once a pixel. Auto: on GPUs in occlusion-culled frames whose key image
// exceeds kAutoBinnedKeyBytes, where the key reads miss the cache (0.93x at 100M @4096² on an
// H200); not where the keys stay in cache (1.13x at 6M @1024²) or screen bins keep their
// accesses local (1.13x at 6M @4096²), nor on CPU devices (2.4x on lavapipe):
// docs/performance.md.
enum class PixelBatch { Auto, On, Off };
PixelBatch parse_pixel_batch(const std::string& text);  // `--pixel-batch auto|on|off`
constexpr uint32_t kBatchedPixels = 4;
// `--occlusion-survivors auto|workgroup|list|binned`
OcclusionSurvivors parse_occlusion_survivors(const std::string& text);
// Whether culled frames (colour and ID alike) first mark each hiz tile with its pixels' depths
// where the spheres now at the particles the last deferred-shaded frame of their size showed
// there cover them (shaders/occluder_history.comp), before the first marks' sample: in a
// simulation's frames, or a repeated one, nearly the front the frame will show, and closer than
// any sphere's centre marks it. The image is the same either way; more may be culled. Auto:
// where the survivors are listed (GPUs); not where they are gathered per workgroup (CPU devices,
// where its pass costs what it saves: 1.00-1.03x on lavapipe): docs/performance.md.
enum class OccluderHistory { Auto, On, Off };
OccluderHistory parse_occluder_history(const std::string& text);  // `--occluder-history`

struct RasterOptions {
  Renderer renderer = Renderer::Compute;
  ScreenBins screen_bins = ScreenBins::Auto;
  // Whether binned frames draw pass 1 in shared key tiles, where the device (64-bit shared
  // atomics, 32 KiB of shared memory) and the image size allow; otherwise in screen_bins_x x
  // screen_bins_x bins straight into the key image. Auto is off until a GPU measures them
  // faster (docs/performance.md): on a CPU device (lavapipe), whose shared memory is ordinary
  // memory, they measured 2x slower.
  SharedTiles shared_tiles = SharedTiles::Auto;
  DeferredShading deferred_shading = DeferredShading::Auto;
  // Whether pass 1 reads a pixel's key before its atomicMin and skips the atomic when the key is
  // already nearer. Off: no read, an atomic for every covered pixel (docs/performance.md
  // compares them).
  bool early_depth_test = true;
  OcclusionCulling occlusion_culling = OcclusionCulling::Auto;
  OcclusionSurvivors occlusion_survivors = OcclusionSurvivors::Auto;
  OccluderHistory occluder_history = OccluderHistory::Auto;
  PixelBatch pixel_batch = PixelBatch::Auto;
  uint32_t screen_bins_x = 32;       // bins across and down the image, 1..kMaxScreenBinsX
  uint32_t large_threshold = 1024;   // pixels in a footprint's box before the large pass takes it
  uint32_t large_groups = 1024;      // workgroups of the large pass (enough to fill an H100)
  bool exportable_keys = false;      // keys in memory CUDA can import (cuda_interop/)
  uint32_t large_tile_capacity = 0;  // tile work items of the large pass; 0: from the image size
  uint64_t chunk_particles = 0;      // particles per buffer; 0: as many as one allocation holds
                                     // (at most kMostChunkParticles); shared buffers are read
                                     // in pieces of as many
  // Where occlusion culling lists its survivors, the marks of its first pass come from one run
  // of 8 particles in every marked_runs_every (shaders/occluders.comp), and pass 1 reads from
  // cull_streams places of the input at once, each of its threads testing cull_batches particles
  // (rasterize_occluded_list.comp); 0: kMarkedRunsEvery (kMarkedRunsAfterHistory in a frame
  // that first marked the occluder history), kCullStreams, kCullBatches.
  uint32_t marked_runs_every = 0;
  uint32_t cull_streams = 0;
  uint32_t cull_batches = 0;
  // The culling pass dispatched in cull_parts parts, the dilated marks rebuilt before each part
  // after the first, so that its one-word test sees the marks of the parts before; 0: kCullParts.
  uint32_t cull_parts = 0;
  // Whether the culling pass's one-word test first reads the coarse word of the sphere's centre:
  // the farthest of its dilated words over a square of kCoarseTiles hiz tiles (32 pixels). It
  // hides the same spheres; off, every sphere reads its own word (docs/performance.md).
  bool coarse_words = true;
};
constexpr uint32_t kMarkedRunsEvery = 2, kMarkedRunsAfterHistory = 4;
constexpr uint32_t kCullStreams = 64, kCullBatches = 8, kCullParts = 1;
constexpr uint32_t kMostMarkedRunsEvery = 1u << 16, kMostCullStreams = 1u << 12;
constexpr uint32_t kMostCullParts = 64;
// The culling pass keeps room to queue the index of every particle a thread tests (4 bytes
// each, 8 KiB a workgroup at most), and sums its counts of each kind in 16 bits.
constexpr uint32_t kMostCullBatches = 16;
// The particles of one buffer: the culling pass queues their indices with the top bit free
// (rasterize_occluded_list.comp), and spreads a chunk over its streams in 32-bit arithmetic, in
// runs of up to kMostCullStreams x 128 x kMostCullBatches particles, which the chunk rounded up
// to them must stay below 2^32 for.
constexpr uint64_t kMostChunkParticles = uint64_t{1} << 31;
static_assert(kMostChunkParticles <= uint64_t{1} << 31 &&
              kMostChunkParticles + uint64_t{kMostCullStreams} * 128 * kMostCullBatches <
                  uint64_t{1} << 32);

}  // namespace vki
