// What a renderer is asked for and what it returns for one frame: the delivered arrays (only
// those requested are produced and read back), particle counts, and per-stage timings.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "render/camera.hpp"
#include "render/style.hpp"

namespace vki {

struct FrameRequest {
  uint32_t width = 1024, height = 1024;
  Camera camera;
  RenderStyle style;
  bool want_rgba = true;    // RGBA8, background filled in
  bool want_depth = false;  // float32 ray distance, +inf for background
  bool want_ids = false;    // int64 input index of the visible particle, -1 for background
  Quality quality = Quality::Exact;
  double splat_below_px = 0.25;  // fast quality's threshold
};

struct FrameCounts {
  uint64_t input = 0;
  uint64_t skipped = 0;   // non-finite position, or radius not positive and finite
  uint64_t culled = 0;    // behind the eye, containing the eye, or covering no pixel center
  uint64_t large = 0;     // drawn by the large-footprint pass
  uint64_t splats = 0;    // drawn as one-pixel splats (fast quality)
  uint64_t occluded = 0;  // in view, skipped behind occlusion culling's hiz marks (not drawn)
  uint64_t in_view() const { return input - skipped - culled; }
};

// Milliseconds. GPU stages come from timestamp queries where the device has them.
struct FrameTimings {
  double upload_ms = 0;
  std::optional<double> render_ms;
  std::optional<double> binning_ms;  // the part of render_ms spent in the screen-bin sort
  std::optional<double> shading_ms;  // the part of render_ms spent in deferred shading
  // With occlusion culling, the parts of render_ms in its first hiz marks (of every particle, or
  // of a sample where the survivors are listed), in pass 1 culled behind them, and in testing
  // again and drawing the survivor list.
  std::optional<double> occluders_ms, occlusion_cull_ms, occlusion_survivors_ms;
  std::optional<double> survivor_binning_ms;  // of occlusion_survivors_ms, sorting the list
  std::optional<double> resolve_ms;
  double readback_ms = 0;
  double total_ms = 0;  // wall clock of the whole render() call
};

struct Frame {
  uint32_t width = 0, height = 0;
  std::vector<uint32_t> rgba;  // row-major, row 0 at the top, red in the low byte
  std::vector<float> depth;
  std::vector<int64_t> ids;
  FrameCounts counts;
  FrameTimings timings;
  bool screen_binned = false;     // pass 1 read the particles in screen-binned order
  bool shared_tiles = false;      // and drew them into shared key tiles (rasterize_tiles.comp)
  bool deferred_shading = false;  // colour keys were shaded once per pixel (shade.comp)
  bool occlusion_culled = false;  // pass 1 dropped spheres behind every particle's hiz marks
  bool survivors_binned = false;  // and drew its survivor list sorted into screen bins
  bool occluder_history = false;  // and marked a frame before's front first (RasterOptions)
  bool pixels_batched = false;    // pass 1 read kBatchedPixels keys ahead (RasterOptions)
};

}  // namespace vki
