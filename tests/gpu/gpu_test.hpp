// Shared by the GPU tests: skip (never pass) without a CUDA device, and the Vulkan context on the
// device CUDA uses, found by UUID, with the validation layer on.
#pragma once

#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <vector>

#include "cuda_interop/vulkan_device.hpp"
#include "device_upload.hpp"
#include "vk/context.hpp"

namespace vki::test {

inline bool cuda_present() { return cuda::cuda_device_count() > 0; }

inline vk::Context& cuda_vulkan_context() {
  static vk::Context context(vk::ContextOptions{cuda::vulkan_device_request(0), true});
  return context;
}

// Fresh device memory holding `host`, landed before this returns (see device_upload.hpp).
template <class T>
T* upload_to_device(const std::vector<T>& host) {
  T* device = nullptr;
  EXPECT_EQ(copy_to_new_device_memory(host, &device), cudaSuccess);
  return device;
}

}  // namespace vki::test

#define VKI_SKIP_WITHOUT_CUDA()                                                           \
  do {                                                                                    \
    if (!::vki::test::cuda_present())                                                     \
      GTEST_SKIP() << "no CUDA device: cudaGetDeviceCount found none (GPU test skipped)"; \
  } while (0)
