// The compute-shader sphere rasterizer (DESIGN.md, "Compute-shader rasterization first"). Each
// sphere is projected by one thread; footprints up to `large_threshold` pixels are drawn by that
// thread, bigger ones are cut into tiles that a second pass spreads over many workgroups. Every
// covered pixel gets the exact ray-sphere entry distance and an atomicMin of its 64-bit key. A
// decode pass turns colour keys into RGBA8 and depth on the device, so only the requested arrays
// are read back.
//
// Positions reach the GPU relative to the eye: the host subtracts the eye in double precision
// before converting to float32, which keeps scenes far from the origin precise.
#pragma once

#include <memory>

#include "io/particles.hpp"
#include "render/frame.hpp"
#include "render/graphics_sphere_pass.hpp"
#include "vk/buffer.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/context.hpp"

namespace vki {

// Which pipeline draws the spheres; both give the same key image (render/graphics_sphere_pass.hpp).
enum class Renderer { Compute, Graphics };
Renderer parse_renderer(const std::string& text);  // `--renderer compute|graphics`

struct RasterOptions {
  Renderer renderer = Renderer::Compute;
  uint32_t large_threshold = 1024;   // pixels in a footprint's box before the large pass takes it
  uint32_t large_groups = 1024;      // workgroups of the large pass (enough to fill an H100)
  bool exportable_keys = false;      // keys in memory CUDA can import (cuda_interop/)
  uint32_t large_tile_capacity = 0;  // tile work items of the large pass; 0: from the image size
};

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
  void resolve(const FrameRequest& request, Frame& frame);
  void read_ids(Frame& frame);
  vk::Buffer& key_buffer() { return keys_; }

  // The largest width*height this device can render in one key buffer.
  uint64_t max_pixels() const;

 private:
  void check_request(const FrameRequest& request) const;
  void prepare(const FrameRequest& request, uint64_t particles, Frame& frame);
  void record_raster(VkCommandBuffer cb, const FrameRequest& request);
  uint32_t large_tile_capacity(const FrameRequest& request) const;

  vk::Context& context_;
  RasterOptions options_;
  const vk::ComputePipeline &small_pass_, &large_pass_, &decode_pass_;
  std::unique_ptr<GraphicsSpherePass> graphics_pass_;  // Renderer::Graphics only
  vk::Buffer spheres_, scalars_, ids_, large_tiles_, large_list_, counters_, params_;
  vk::Buffer keys_, rgba_, depth_;
  vk::Buffer staging_;  // reused by uploads on devices whose memory the host cannot map
  uint64_t particle_count_ = 0;
  bool has_ids_ = false;
  std::pair<double, double> scalar_range_{0, 1};
  struct Source {  // what render_keys reads: our own upload, or a shared buffer
    uint64_t spheres = 0, scalars = 0;
    glm::vec3 origin{0.0f};
  } source_;
};

}  // namespace vki
