// Queue-family ownership transfers for memory shared with CUDA. A buffer created with
// VK_SHARING_MODE_EXCLUSIVE that another API (CUDA) writes must be acquired from
// VK_QUEUE_FAMILY_EXTERNAL before Vulkan uses it, and released back to it afterwards (Vulkan
// spec, "Queue Family Ownership Transfer"; the external side's half is implicit). Record the
// acquire first and the release last in the command buffer that uses the buffer. These order
// nothing between the APIs: the timeline semaphores (frame_handoff.hpp) do that.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

namespace vki::vk {
class Buffer;
}

namespace vki::cuda {

void acquire_from_external(VkCommandBuffer cb, const vk::Buffer& buffer, uint32_t queue_family);
void release_to_external(VkCommandBuffer cb, const vk::Buffer& buffer, uint32_t queue_family);

}  // namespace vki::cuda
