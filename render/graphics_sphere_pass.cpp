#include "render/graphics_sphere_pass.hpp"

#include <algorithm>

#include "shaders/common/sphere_quads.glsl"
#include "shaders/spirv.hpp"
#include "util/error.hpp"

namespace vki {

GraphicsSpherePass::GraphicsSpherePass(vk::Context& context)
    : context_(context),
      pipeline_(context, vk::GraphicsPipelineDesc{shaders::sphere_quad(), shaders::sphere_ray(),
                                                  sizeof(uint64_t)}) {
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(context.physical_device(), &properties);
  max_width_ =
      std::min(properties.limits.maxFramebufferWidth, properties.limits.maxViewportDimensions[0]);
  max_height_ =
      std::min(properties.limits.maxFramebufferHeight, properties.limits.maxViewportDimensions[1]);
}

void GraphicsSpherePass::check_extent(uint32_t width, uint32_t height) const {
  VKI_REQUIRE(
      width <= max_width_ && height <= max_height_, UsageError,
      "--size " << width << "x" << height << ": the graphics renderer draws into one "
                << "framebuffer, and " << context_.info().name
                << " allows at most maxFramebufferWidth x maxFramebufferHeight = " << max_width_
                << "x" << max_height_ << " (the compute renderer has no such limit)");
}

void GraphicsSpherePass::record(VkCommandBuffer cb, uint64_t params, uint32_t width,
                                uint32_t height, uint64_t sphere_count) {
  check_extent(width, height);
  // Submissions are waited for, so the old image is no longer in use.
  if (!depth_ || depth_.width() != width || depth_.height() != height)
    depth_ = vk::DepthAttachment(context_, width, height);
  depth_.begin_rendering(cb, 1.0f);
  pipeline_.bind(cb, &params, width, height);
  for (uint64_t first = 0, draw = 0; first < sphere_count; first += glsl::kSpheresPerDraw, ++draw) {
    uint64_t spheres = std::min<uint64_t>(sphere_count - first, glsl::kSpheresPerDraw);
    vkCmdDraw(cb, static_cast<uint32_t>(6 * spheres), 1, 0, static_cast<uint32_t>(draw));
  }
  depth_.end_rendering(cb);
}

}  // namespace vki
