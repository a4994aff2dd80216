// A timeline semaphore: a 64-bit counter that the GPU and the host (and, once exported, CUDA)
// signal and wait on. vkinsitu orders "step n written" / "frame n done reading" with these.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

namespace vki::vk {

class Context;

class TimelineSemaphore {
 public:
  TimelineSemaphore(Context& context, uint64_t initial_value = 0, bool exportable = false);
  ~TimelineSemaphore();
  TimelineSemaphore(const TimelineSemaphore&) = delete;
  TimelineSemaphore& operator=(const TimelineSemaphore&) = delete;

  VkSemaphore handle() const { return semaphore_; }
  uint64_t value() const;
  void signal(uint64_t value);  // from the host
  // Waits until the counter reaches `value`; false if `timeout_ns` passed first.
  bool wait(uint64_t value, uint64_t timeout_ns) const;
  int export_fd() const;  // a new fd the caller owns; exportable semaphores only

 private:
  Context& context_;
  VkSemaphore semaphore_ = VK_NULL_HANDLE;
  bool exportable_;
};

}  // namespace vki::vk
