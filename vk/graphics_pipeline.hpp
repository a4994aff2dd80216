// A headless graphics pipeline for dynamic rendering (VK_KHR_dynamic_rendering, no render pass
// objects), built from embedded vertex and fragment SPIR-V, and the depth image it draws into.
// As with compute pipelines, shaders read every buffer through device addresses, so the only
// interface is a push-constant block; there are no vertex buffers, colour attachments or
// descriptor sets. Viewport and scissor are dynamic, so one pipeline serves every image size.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>

namespace vki::vk {

class Context;

struct GraphicsPipelineDesc {
  std::span<const uint32_t> vertex_spirv, fragment_spirv;
  uint32_t push_constant_bytes = 0;  // visible to both stages
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
  VkCompareOp depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;  // depth writes on
};

class GraphicsPipeline {
 public:
  GraphicsPipeline(Context& context, const GraphicsPipelineDesc& desc);
  ~GraphicsPipeline();
  GraphicsPipeline(const GraphicsPipeline&) = delete;
  GraphicsPipeline& operator=(const GraphicsPipeline&) = delete;

  // Binds the pipeline, pushes `constants` and sets viewport and scissor to the whole image;
  // call inside a rendering scope (DepthAttachment::begin_rendering).
  void bind(VkCommandBuffer cb, const void* constants, uint32_t width, uint32_t height) const;

 private:
  void release();

  Context& context_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  uint32_t push_constant_bytes_;
};

// A device-local depth image with its view, the only attachment of a headless pass.
class DepthAttachment {
 public:
  DepthAttachment() = default;
  DepthAttachment(Context& context, uint32_t width, uint32_t height,
                  VkFormat format = VK_FORMAT_D32_SFLOAT);
  ~DepthAttachment();
  DepthAttachment(DepthAttachment&& other) noexcept;
  DepthAttachment& operator=(DepthAttachment&& other) noexcept;
  DepthAttachment(const DepthAttachment&) = delete;
  DepthAttachment& operator=(const DepthAttachment&) = delete;

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  explicit operator bool() const { return image_ != VK_NULL_HANDLE; }

  // Starts rendering into the whole image, cleared to `clear_depth` (the previous contents are
  // discarded, and so are these when rendering ends: only the pass's side effects are kept).
  void begin_rendering(VkCommandBuffer cb, float clear_depth) const;
  void end_rendering(VkCommandBuffer cb) const;

 private:
  void release();

  Context* context_ = nullptr;
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  uint32_t width_ = 0, height_ = 0;
  PFN_vkCmdBeginRenderingKHR begin_ = nullptr;
  PFN_vkCmdEndRenderingKHR end_ = nullptr;
};

}  // namespace vki::vk
