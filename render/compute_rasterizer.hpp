// The compute-shader sphere rasterizer (DESIGN.md, "Compute-shader rasterization first"). Each
// sphere is projected by one thread (in screen-binned order for big images); footprints up to
// `large_threshold` pixels are drawn by that thread, bigger ones are cut into tiles that a second
// pass spreads over many workgroups. Every covered pixel gets the exact ray-sphere entry distance
// and an atomicMin of its 64-bit key. A decode pass turns colour keys into RGBA8 and depth on the
// device, so only the requested arrays are read back.
//
// Positions reach the GPU relative to the eye: the host subtracts the eye in double precision
// before converting to float32, which keeps scenes far from the origin precise.
#pragma once

#include <memory>
#include <vector>

#include "io/particles.hpp"
#include "render/frame.hpp"
#include "render/graphics_sphere_pass.hpp"
#include "render/raster_options.hpp"
#include "vk/buffer.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/context.hpp"
#include "vk/timestamps.hpp"

namespace vki {

// When resolve() brings the decoded RGBA to the host: in the call, or later by read_rgba().
enum class Readback { Now, Later };

// Workgroups of the screen-binning passes for `items` items (bin_group_items of them each,
// shaders/common/raster_params.glsl), and the most they need for any count up to `capacity`:
// the grid for the survivor list, whose count only the GPU knows.
uint64_t bin_groups(uint64_t items);
uint64_t most_bin_groups(uint64_t capacity);

// Whether occlusion culling lists its survivors for a pass of their own on `device`
// (OcclusionSurvivors): auto on GPUs. The list's culling pass lays out its queues by subgroup
// (rasterize_occluded_list.comp), so it needs its subgroups full, which Vulkan promises only to a
// pipeline that asks (vk::full_subgroups_of): where the device cannot, auto gathers them per
// workgroup and list or binned are refused (UsageError).
bool survivors_listed(OcclusionSurvivors survivors, const vk::DeviceInfo& device);

// Whether a binned frame of this size can draw pass 1 in shared key tiles: its bins of
// kBinTileSide x kBinTileSide pixels number at most kScreenBins (images up to 16.7 Mpixels).
bool shared_tiles_fit(uint32_t width, uint32_t height);

// Zero copy: spheres another API (CUDA) writes into Vulkan buffers, rendered in place. `spheres`
// holds float32 (x, y, z, radius) per particle, positions minus `origin` (so the writer keeps
// float32 precision near its own origin); `scalars` one float32 each, or null. The caller
// orders the writes before the render (timeline semaphores, cuda_interop/frame_handoff.hpp).
struct SharedSpheres {
  const vk::Buffer* spheres = nullptr;
  const vk::Buffer* scalars = nullptr;
  uint64_t count = 0;
  glm::dvec3 origin{0.0};
  std::pair<double, double> scalar_range{0.0, 1.0};  // colour map range of the scalars
};

// Refuses, with how many bytes it needs, an upload of `particles` (16 bytes each, 4 more for a
// scalar or a global index, plus per-chunk work buffers, 16 bytes per image pixel: keys, RGBA8,
// depth, and `pass_bytes` of optional passes' buffers) that the device's memory cannot hold.
void check_particle_memory(const vk::DeviceInfo& info, const Particles& particles,
                           bool with_scalars, uint64_t chunk_particles, uint64_t image_pixels,
                           uint64_t pass_bytes = 0);

enum class Payload : uint32_t { Color = 0, Id = 1 };  // raster_params.glsl kPayload*

class ComputeRasterizer {
 public:
  explicit ComputeRasterizer(vk::Context& context, RasterOptions options = {});

  // Everything a request asks for: colour keys decoded to RGBA8/depth, then ID keys if wanted.
  Frame render(const Particles& particles, const FrameRequest& request);

  // The steps render() is made of, for callers that composite keys between them (sort-last):
  // upload the particles (rebased on the request's eye), render keys of one payload into
  // key_buffer(), decode the colour keys there into the frame's RGBA8/depth, read ID keys.
  void upload(const Particles& particles, const FrameRequest& request, Frame& frame);
  // Instead of upload(): the next render_keys read `shared` in place (nothing is copied). The
  // buffers must stay alive and unchanged until the frame's keys are rendered.
  void use_shared(const SharedSpheres& shared, const FrameRequest& request, Frame& frame);
  void render_keys(const FrameRequest& request, Payload payload, Frame& frame);
  // Readback::Later leaves the decoded RGBA on the device, for read_rgba() (depth is read now).
  void resolve(const FrameRequest& request, Frame& frame, Readback rgba = Readback::Now);
  // The RGBA of the last resolve, into `rgba` (resized): from another thread too, as long as no
  // other call of this rasterizer runs meanwhile (the in situ session's background writer).
  void read_rgba(std::vector<uint32_t>& rgba);
  void read_ids(Frame& frame);
  vk::Buffer& key_buffer() { return keys_; }

  // The largest width*height this device can render in one key buffer.
  uint64_t max_pixels() const;
  // Particles per sphere buffer: more are uploaded into several buffers, rendered in turn.
  uint64_t chunk_particles() const;

 private:
  void check_request(const FrameRequest& request) const;
  void prepare(const FrameRequest& request, uint64_t particles, uint64_t largest_chunk,
               Frame& frame);
  // Which of pass 1's variants a frame runs (choose_passes).
  struct PassChoice {
    bool binned = false, tiles = false, culled = false, survivors_binned = false;
    bool pixels_batched = false;
  };
  PassChoice choose_passes(const FrameRequest& request) const;
  void record_small_pass(VkCommandBuffer cb, const FrameRequest& request, uint64_t params,
                         size_t chunk, const PassChoice& passes, vk::Timestamps& timestamps);
  // Whether a culled frame of this size first marks history_ (the last colour frame's was of
  // its size).
  bool marks_history(const FrameRequest& request) const {
    return history_pass_ && history_width_ == request.width && history_height_ == request.height;
  }
  void record_raster(VkCommandBuffer cb, const FrameRequest& request, const PassChoice& passes,
                     vk::Timestamps& timestamps);
  void record_screen_bins(VkCommandBuffer cb, uint64_t params, uint64_t groups,
                          const vk::ComputePipeline& count, const vk::ComputePipeline& scatter);
  uint32_t large_tile_capacity(const FrameRequest& request) const;
  uint64_t occlusion_bytes(const FrameRequest& request, uint64_t chunk) const;
  // The hiz marks, and their dilations where the survivors are listed (common/hiz.glsl).
  uint64_t hiz_buffer_bytes(const FrameRequest& request) const;
  // Pass 1's specialization constants: kPass1Shades, kEarlyDepthTest (shaders/common/raster.glsl),
  // kPixelBatch (common/draw_particle.glsl; id 2 is the binning passes' own; 1 here, pass1()
  // makes the batching twin), kMarksBySwap (common/hiz.glsl).
  std::vector<uint32_t> pass1_constants() const;
  // One of pass 1's pipelines as a frame runs it: `pass` itself (each pixel in turn), or the
  // same shader batching pixels, created on first use.
  const vk::ComputePipeline& pass1(const vk::ComputePipeline& pass, const PassChoice& passes) const;

  vk::Context& context_;
  RasterOptions options_;
  bool deferred_;  // colour frames: pass 1 writes index keys, shade.comp shades them
  const vk::ComputePipeline &small_pass_, &large_pass_, &shade_pass_, &decode_pass_;
  const vk::ComputePipeline &bin_count_pass_, &bin_scan_pass_, &bin_scatter_pass_;
  const vk::ComputePipeline* tile_pass_ = nullptr;       // where the device has what it needs
  const vk::ComputePipeline* occluders_pass_ = nullptr;  // where occlusion culling may run
  const vk::ComputePipeline* occluded_pass_ = nullptr;
  uint32_t marked_runs_every_ = 1;  // occluders_pass_'s sample (shaders/occluders.comp)
  uint32_t cull_streams_ = 1;       // occluded_pass_'s (rasterize_occluded_list.comp)
  uint32_t cull_batches_ = 1;       // occluded_pass_'s (rasterize_occluded_list.comp)
  uint32_t cull_parts_ = 1;         // occluded_pass_'s (rasterize_occluded_list.comp)
  const vk::ComputePipeline* survivors_pass_ = nullptr;  // and lists the spheres it keeps
  const vk::ComputePipeline* dilate_pass_ = nullptr;     // and dilates the first marks for it
  // RasterOptions::occluder_history: its pass, and the frame size whose shading last wrote
  // history_ (0 x 0: none), whose marks this frame makes first where its size is the same.
  const vk::ComputePipeline* history_pass_ = nullptr;
  uint32_t history_width_ = 0, history_height_ = 0;
  // The first marks' sample after the history's marks (occluders_pass_ and marked_runs_every_
  // without them): sparser, since the history gives most of the front.
  struct {
    const vk::ComputePipeline* pass = nullptr;
    uint32_t runs_every = 1;
  } history_sample_;
  // The binning passes over the survivor list, where it may be binned.
  const vk::ComputePipeline *survivor_count_pass_ = nullptr, *survivor_scatter_pass_ = nullptr;
  std::unique_ptr<GraphicsSpherePass> graphics_pass_;  // Renderer::Graphics only
  struct ChunkBuffers {                                // one upload chunk's particle data
    vk::Buffer spheres, scalars, ids;
  };
  std::vector<ChunkBuffers> uploaded_;
  vk::Buffer large_tiles_, large_list_, counters_, params_;
  // Screen-binned order: a slot per particle, each particle's bin, the bins' tallies, and the
  // bins' segments for the shared-tile pass.
  vk::Buffer order_, bin_of_, bins_, segments_;
  vk::Buffer hiz_;        // occlusion culling: the hiz marks (common/hiz.glsl)
  vk::Buffer history_;    // and the particle a hiz tile showed (occluder_history.comp)
  vk::Buffer survivors_;  // and the survivor list
  // Its screen-binned order: each footprint's bin, the bins' tallies, a slot per footprint.
  vk::Buffer survivor_bin_of_, survivor_bins_, survivor_order_;
  vk::Buffer keys_, rgba_, depth_;
  vk::Buffer staging_;            // reused by uploads on devices whose memory the host cannot map
  vk::Buffer readback_;           // and by readbacks
  uint64_t resolved_pixels_ = 0;  // of the last resolve with RGBA, for read_rgba()
  uint64_t particle_count_ = 0, largest_chunk_ = 0;
  std::pair<double, double> scalar_range_{0, 1};
  struct Chunk {  // what one pass of render_keys reads: our own upload, or a shared buffer
    uint64_t spheres = 0, scalars = 0, ids = 0;  // device addresses; 0: none
    uint64_t first = 0, count = 0;               // the particles' indices, first + [0, count)
  };
  std::vector<Chunk> chunks_;
  glm::vec3 origin_{0.0f};  // subtracted from the chunks' positions in the shaders
};

}  // namespace vki
