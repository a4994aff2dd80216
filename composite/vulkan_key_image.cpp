#include "composite/vulkan_key_image.hpp"

#include "shaders/spirv.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

struct CombinePush {
  uint64_t dst, src;
  uint32_t count;
};

}  // namespace

void record_combine(vk::Context& context, VkCommandBuffer cb, uint64_t dst, uint64_t src,
                    uint32_t count) {
  CombinePush push{dst, src, count};
  vk::Grid grid =
      vk::grid_for((uint64_t{count} + 255) / 256, context.info().max_compute_work_group_count[0]);
  context.pipeline(shaders::combine(), sizeof(CombinePush)).dispatch(cb, &push, grid.x, grid.y);
}

VulkanKeyImage::VulkanKeyImage(vk::Context& context, vk::Buffer& keys, uint32_t width,
                               uint32_t height)
    : context_(context), keys_(keys), width_(width), height_(height) {
  VKI_REQUIRE(
      keys.size() >= uint64_t{width} * height * 8, Error,
      "key buffer of " << keys.size() << " bytes is too small for " << width << "x" << height);
}

void VulkanKeyImage::read(Region region, std::span<uint64_t> out) {
  VKI_REQUIRE(out.size() == pixels(region), Error, "read of a region into a span of another size");
  keys_.read(std::as_writable_bytes(out), readback_, offset(region));
}

void VulkanKeyImage::receive(Region region, std::span<const std::byte> message,
                             const PixelCodec& codec, ReceiveMode mode) {
  const uint64_t n = pixels(region);
  scratch_.resize(n);
  codec.decode(message, scratch_);
  if (mode == ReceiveMode::Copy) {
    keys_.upload(std::as_bytes(std::span(scratch_)), upload_, offset(region));
    return;
  }
  if (!incoming_ || incoming_.size() < n * 8)
    incoming_ = vk::Buffer(context_, n * 8, vk::MemoryIntent::DeviceLocal);
  incoming_.upload(std::as_bytes(std::span(scratch_)), upload_);
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    record_combine(context_, cb, keys_.address() + offset(region), incoming_.address(),
                   static_cast<uint32_t>(n));
    vk::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
  });
}

void VulkanKeyImage::quantize(const PixelCodec& codec) {
  scratch_.resize(uint64_t{width_} * height_);
  keys_.read(std::as_writable_bytes(std::span(scratch_)), readback_);
  codec.quantize(scratch_);
  keys_.upload(std::as_bytes(std::span(scratch_)), upload_);
}

DepthRange VulkanKeyImage::depth_range() {
  scratch_.resize(uint64_t{width_} * height_);
  keys_.read(std::as_writable_bytes(std::span(scratch_)), readback_);
  return composite::depth_range(scratch_);
}

}  // namespace vki::composite
