// Vulkan result checking that stays on in release builds. A failed call throws VulkanError carrying
// the VkResult and the call that failed, so a user reads "vkAllocateMemory: VK_ERROR_OUT_OF_DEVICE_
// MEMORY" instead of a crash.
#pragma once

#include <vulkan/vulkan.h>

#include <string>

#include "util/error.hpp"

namespace vki::vk {

class VulkanError : public Error {
 public:
  VulkanError(VkResult result, const std::string& what);
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

const char* result_name(VkResult result);

// A Vulkan info struct with its sType (and pNext chain) set and every other field zeroed.
template <class T>
T make(VkStructureType type, const void* next = nullptr) {
  T s{};
  s.sType = type;
  s.pNext = const_cast<decltype(s.pNext)>(next);
  return s;
}

inline void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS) throw VulkanError(result, what);
}

}  // namespace vki::vk

#define VKI_VK(call) ::vki::vk::check((call), #call)
