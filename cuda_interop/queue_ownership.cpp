#include "cuda_interop/queue_ownership.hpp"

#include "vk/buffer.hpp"

namespace vki::cuda {
namespace {

constexpr VkPipelineStageFlags kUseStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags kUseAccess = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                                     VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;

void transfer(VkCommandBuffer cb, const vk::Buffer& buffer, uint32_t from, uint32_t to,
              VkPipelineStageFlags src_stage, VkAccessFlags src_access,
              VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkBufferMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
  barrier.srcAccessMask = src_access;
  barrier.dstAccessMask = dst_access;
  barrier.srcQueueFamilyIndex = from;
  barrier.dstQueueFamilyIndex = to;
  barrier.buffer = buffer.handle();
  barrier.offset = 0;
  barrier.size = VK_WHOLE_SIZE;
  vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 0, nullptr, 1, &barrier, 0, nullptr);
}

}  // namespace

void acquire_from_external(VkCommandBuffer cb, const vk::Buffer& buffer, uint32_t queue_family) {
  // The acquire's source access is ignored (it belongs to the external queue).
  transfer(cb, buffer, VK_QUEUE_FAMILY_EXTERNAL, queue_family, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
           kUseStages, kUseAccess);
}

void release_to_external(VkCommandBuffer cb, const vk::Buffer& buffer, uint32_t queue_family) {
  // The release's destination access is ignored (it belongs to the external queue).
  transfer(cb, buffer, queue_family, VK_QUEUE_FAMILY_EXTERNAL, kUseStages, kUseAccess,
           VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
}

}  // namespace vki::cuda
