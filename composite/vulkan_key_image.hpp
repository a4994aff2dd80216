// The Vulkan combine backend: the key image stays in the device buffer it was rendered into.
// Sends read back only their region; received regions are uploaded and min-combined by a compute
// pass (shaders/combine.comp), so on a GPU the combine runs at device memory speed.
#pragma once

#include <vector>

#include "composite/key_image.hpp"
#include "vk/buffer.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/context.hpp"

namespace vki::composite {

// Records dst[i] = min(dst[i], src[i]) for `count` keys at the two device addresses.
void record_combine(vk::Context& context, VkCommandBuffer cb, uint64_t dst, uint64_t src,
                    uint32_t count);

// The memory a VulkanKeyImage works in, kept by its owner from frame to frame so that neither
// the staging buffers nor the decoded keys are allocated and faulted in again each frame.
struct VulkanKeyScratch {
  vk::Buffer incoming;         // device copy of the last received region
  vk::Buffer readback;         // staging of the image's reads
  vk::Buffer upload;           // and of its uploads
  std::vector<uint64_t> keys;  // a decoded message, or the whole image (quantize, depth_range)
};

class VulkanKeyImage : public KeyImage {
 public:
  // `keys` holds width*height keys; it and `scratch` must outlive this object.
  VulkanKeyImage(vk::Context& context, vk::Buffer& keys, uint32_t width, uint32_t height,
                 VulkanKeyScratch& scratch);
  uint32_t width() const override { return width_; }
  uint32_t height() const override { return height_; }
  const char* backend() const override { return "vulkan"; }
  void read(Region region, std::span<uint64_t> out) override;
  void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
               ReceiveMode mode) override;
  void quantize(const PixelCodec& codec) override;
  DepthRange depth_range() override;

 private:
  uint64_t offset(Region region) const { return uint64_t{region.row_begin} * width_ * 8; }
  std::vector<uint64_t>& read_all();  // the whole image, in scratch_.keys
  // Decodes `message` into `count` keys of `target` from `byte_offset` on: straight into its
  // memory where that is mapped (unified memory: lavapipe), else through the scratch keys.
  void decode_into(vk::Buffer& target, uint64_t byte_offset, uint64_t count,
                   std::span<const std::byte> message, const PixelCodec& codec);

  vk::Context& context_;
  vk::Buffer& keys_;
  uint32_t width_, height_;
  VulkanKeyScratch& scratch_;
};

}  // namespace vki::composite
