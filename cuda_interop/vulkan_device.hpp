// The Vulkan device that shares memory with a CUDA device is the one with the same UUID (CUDA's
// cudaDeviceProp::uuid and Vulkan's VkPhysicalDeviceIDProperties::deviceUUID agree on NVIDIA).
// This gives the ContextOptions::device request that picks it; the Context then fails with every
// device's UUID listed if none matches.
#pragma once

#include <string>

namespace vki::cuda {

// "uuid:<uuid of CUDA device `cuda_device`>", for vk::ContextOptions::device. Throws UsageError
// when CUDA has no such device.
std::string vulkan_device_request(int cuda_device = 0);

// The number of CUDA devices, 0 when the runtime finds none (no driver, no GPU).
int cuda_device_count();

}  // namespace vki::cuda
