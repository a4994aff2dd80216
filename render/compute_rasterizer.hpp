// The compute-shader sphere rasterizer (DESIGN.md, "Compute-shader rasterization first"). Each
// sphere is projected by one thread; footprints up to `large_threshold` pixels are drawn by that
// thread, bigger ones by a workgroup each in a second pass. Every covered pixel gets the exact
// ray-sphere entry distance and an atomicMin of its 64-bit key. A decode pass turns colour keys
// into RGBA8 and depth on the device, so only the requested arrays are read back.
//
// Positions reach the GPU relative to the eye: the host subtracts the eye in double precision
// before converting to float32, which keeps scenes far from the origin precise.
#pragma once

#include <memory>

#include "io/particles.hpp"
#include "render/frame.hpp"
#include "vk/buffer.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/context.hpp"

namespace vki {

struct RasterOptions {
  uint32_t large_threshold = 1024;  // pixels in a footprint's box before the large pass takes it
  uint32_t large_groups = 512;      // workgroups of the large pass
};

class ComputeRasterizer {
 public:
  explicit ComputeRasterizer(vk::Context& context, RasterOptions options = {});

  Frame render(const Particles& particles, const FrameRequest& request);

  // The largest width*height this device can render in one key buffer.
  uint64_t max_pixels() const;

 private:
  void upload(const Particles& particles, const FrameRequest& request);
  void ensure_frame_buffers(uint64_t pixels, const FrameRequest& request);
  // Records the key clear and both raster passes, with the payload the params buffer names.
  void record_raster(VkCommandBuffer cb);

  vk::Context& context_;
  RasterOptions options_;
  vk::ComputePipeline small_pass_, large_pass_, decode_pass_;
  vk::Buffer spheres_, scalars_, large_list_, counters_, params_;
  vk::Buffer keys_, rgba_, depth_;
  uint64_t particle_count_ = 0;
};

}  // namespace vki
