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
                               uint32_t height, VulkanKeyScratch& scratch)
    : context_(context), keys_(keys), width_(width), height_(height), scratch_(scratch) {
  VKI_REQUIRE(
      keys.size() >= uint64_t{width} * height * 8, Error,
      "key buffer of " << keys.size() << " bytes is too small for " << width << "x" << height);
}

void VulkanKeyImage::read(Region region, std::span<uint64_t> out) {
  VKI_REQUIRE(out.size() == pixels(region), Error, "read of a region into a span of another size");
  keys_.read(std::as_writable_bytes(out), scratch_.readback, offset(region));
}

void VulkanKeyImage::receive(Region region, std::span<const std::byte> message,
                             const PixelCodec& codec, ReceiveMode mode) {
  const uint64_t n = pixels(region);
  if (mode == ReceiveMode::Copy) {
    decode_into(keys_, offset(region), n, message, codec);
    return;
  }
  vk::Buffer& incoming = scratch_.incoming;
  vk::reserve(context_, incoming, n * 8, vk::MemoryIntent::DeviceLocal);
  decode_into(incoming, 0, n, message, codec);
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    record_combine(context_, cb, keys_.address() + offset(region), incoming.address(),
                   static_cast<uint32_t>(n));
    vk::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
  });
}

void VulkanKeyImage::decode_into(vk::Buffer& target, uint64_t byte_offset, uint64_t count,
                                 std::span<const std::byte> message, const PixelCodec& codec) {
  VKI_REQUIRE(byte_offset + count * 8 <= target.size(), Error,
              "decoding " << count << " keys at byte " << byte_offset << " overruns a buffer of "
                          << target.size() << " bytes");
  if (target.host_visible()) {  // no work is in flight: every submit here is waited for
    std::byte* at = static_cast<std::byte*>(target.mapped()) + byte_offset;
    codec.decode(message, std::span(reinterpret_cast<uint64_t*>(at), count));
    return;
  }
  scratch_.keys.resize(count);
  codec.decode(message, scratch_.keys);
  target.upload(std::as_bytes(std::span(scratch_.keys)), scratch_.upload, byte_offset);
}

void VulkanKeyImage::quantize(const PixelCodec& codec) {
  std::vector<uint64_t>& keys = read_all();
  codec.quantize(keys);
  keys_.upload(std::as_bytes(std::span(keys)), scratch_.upload);
}

DepthRange VulkanKeyImage::depth_range() { return composite::depth_range(read_all()); }

std::vector<uint64_t>& VulkanKeyImage::read_all() {
  scratch_.keys.resize(uint64_t{width_} * height_);
  keys_.read(std::as_writable_bytes(std::span(scratch_.keys)), scratch_.readback);
  return scratch_.keys;
}

}  // namespace vki::composite
