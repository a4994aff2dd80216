// The graphics-pipeline twin of the compute rasterizer's sphere passes (`--renderer graphics`):
// vertex-pulled screen-space quads, one per sphere, that cover exactly the pixel box
// sphere_footprint() gives, and a fragment shader that ray-casts each pixel center with the
// compute path's own functions and atomicMin's the same 64-bit key into the same key buffer. The
// key image is therefore the compute renderer's, bit for bit, and order independent; fill,
// counters and decode stay shared with the compute path (render/compute_rasterizer.cpp).
//
// Depth: the key buffer's atomicMin alone defines the image. The pass also draws into a
// D32_SFLOAT attachment (LESS_OR_EQUAL, writes on): the fragment writes its exact distance
// (depth_of_distance in shaders/common/sphere_quads.glsl: an exact, order-keeping bit mapping,
// so no scene scale or near/far plane is needed), declared depth_greater than the quad's depth,
// which is a lower bound of the sphere's distances. Hardware that honours conservative depth may
// then reject a hidden quad's fragments before shading; a fragment it cannot reject still gives
// the exact answer through the atomic. Fragments with side effects may be tested late only
// (lavapipe does): there the attachment neither helps nor costs measurably. lavapipe, 2 busy
// cores, random:1000000 at 1024x1024 (bench_render): compute 1.8-2.5 s, graphics 3.9-6.5 s
// with the attachment and 4.2-4.6 s with the depth test off, within the noise of the machine.
//
// Counters: the vertex stage counts skipped and culled spheres once, at corner 0 (it runs once
// per vertex of a non-indexed draw on immediate-mode GPUs such as NVIDIA's and lavapipe; a
// tiler that shades vertices twice would double-count, never change the image). No sphere is
// "large" here: the rasterizer spreads big quads over the chip by itself.
#pragma once

#include <cstdint>

#include "vk/context.hpp"
#include "vk/graphics_pipeline.hpp"

namespace vki {

class GraphicsSpherePass {
 public:
  explicit GraphicsSpherePass(vk::Context& context);

  // Pipeline stages whose shaders read and write the raster buffers, for the caller's barriers.
  static constexpr VkPipelineStageFlags kShaderStages =
      VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT;

  // A clear UsageError when the device cannot render an image this large in one pass.
  void check_extent(uint32_t width, uint32_t height) const;

  // Records the draw of `sphere_count` spheres with the RasterParams at device address `params`
  // (keys, counters and spheres are the buffers those name). The depth image follows the size.
  void record(VkCommandBuffer cb, uint64_t params, uint32_t width, uint32_t height,
              uint64_t sphere_count);

 private:
  vk::Context& context_;
  vk::GraphicsPipeline pipeline_;
  vk::DepthAttachment depth_;
  uint32_t max_width_ = 0, max_height_ = 0;
};

}  // namespace vki
