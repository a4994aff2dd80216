// The Vulkan combine backend: the key image stays in the device buffer it was rendered into.
// Sends read back only their region; received regions are uploaded and min-combined by a compute
// pass (shaders/combine.comp), so on a GPU the combine runs at device memory speed.
#pragma once

#include "composite/key_image.hpp"
#include "vk/buffer.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/context.hpp"

namespace vki::composite {

// Records dst[i] = min(dst[i], src[i]) for `count` keys at the two device addresses.
void record_combine(vk::Context& context, VkCommandBuffer cb, uint64_t dst, uint64_t src,
                    uint32_t count);

class VulkanKeyImage : public KeyImage {
 public:
  // `keys` holds width*height keys and must outlive this object.
  VulkanKeyImage(vk::Context& context, vk::Buffer& keys, uint32_t width, uint32_t height);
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

  vk::Context& context_;
  vk::Buffer& keys_;
  uint32_t width_, height_;
  vk::Buffer incoming_;  // device copy of the last received region
  vk::Buffer readback_;  // staging of this image's reads, kept from one read to the next
  vk::Buffer upload_;    // and of its uploads: one allocation a frame, not one per message
  std::vector<uint64_t> scratch_;
};

}  // namespace vki::composite
