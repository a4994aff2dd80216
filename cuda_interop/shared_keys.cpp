#include "cuda_interop/shared_keys.hpp"

#include "cuda_interop/queue_ownership.hpp"
#include "util/error.hpp"
#include "vk/context.hpp"

namespace vki::cuda {
namespace {

uint64_t key_bytes(uint32_t width, uint32_t height) { return uint64_t{width} * height * 8; }

}  // namespace

SharedKeyBuffer::SharedKeyBuffer(vk::Context& context, uint32_t width, uint32_t height)
    : context_(context),
      width_(width),
      height_(height),
      buffer_(context, key_bytes(width, height), vk::MemoryIntent::Exportable),
      cuda_(buffer_) {}

void SharedKeyBuffer::copy_from(const vk::Buffer& rendered) {
  const uint64_t bytes = key_bytes(width_, height_);
  VKI_REQUIRE(rendered.size() >= bytes, Error,
              "shared keys: a rendered buffer of " << rendered.size() << " bytes is smaller than "
                                                   << width_ << "x" << height_ << " keys");
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    vk::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    acquire_from_external(cb, buffer_, context_.queue_family());
    VkBufferCopy copy{0, 0, bytes};
    vkCmdCopyBuffer(cb, rendered.handle(), buffer_.handle(), 1, &copy);
    release_to_external(cb, buffer_, context_.queue_family());
  });
}

void SharedKeyBuffer::copy_to(vk::Buffer& rendered) {
  const uint64_t bytes = key_bytes(width_, height_);
  VKI_REQUIRE(rendered.size() >= bytes, Error,
              "shared keys: a rendered buffer of " << rendered.size() << " bytes is smaller than "
                                                   << width_ << "x" << height_ << " keys");
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    acquire_from_external(cb, buffer_, context_.queue_family());
    VkBufferCopy copy{0, 0, bytes};
    vkCmdCopyBuffer(cb, buffer_.handle(), rendered.handle(), 1, &copy);
    release_to_external(cb, buffer_, context_.queue_family());
    vk::barrier(
        cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
}

}  // namespace vki::cuda
