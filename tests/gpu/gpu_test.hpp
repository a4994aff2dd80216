// Shared by the GPU tests: skip (never pass) without a CUDA device, and the Vulkan context on the
// device CUDA uses, found by UUID, with the validation layer on.
#pragma once

#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cuda_interop/vulkan_device.hpp"
#include "vk/context.hpp"

namespace vki::test {

inline bool cuda_present() { return cuda::cuda_device_count() > 0; }

inline vk::Context& cuda_vulkan_context() {
  static vk::Context context(vk::ContextOptions{cuda::vulkan_device_request(0), true});
  return context;
}

// Fresh device memory holding `host`, landed before this returns. A cudaMemcpy from pageable
// memory may return before its DMA reaches the device, and the code under test works on
// non-blocking streams, which do not wait for the legacy default stream: without the device
// synchronization its kernels could read the memory before the copy lands (a combine test failed
// so when other processes loaded the GPU).
template <class T>
T* upload_to_device(const std::vector<T>& host) {
  T* device = nullptr;
  EXPECT_EQ(cudaMalloc(&device, std::max<size_t>(host.size(), 1) * sizeof(T)), cudaSuccess);
  EXPECT_EQ(cudaMemcpy(device, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice),
            cudaSuccess);
  EXPECT_EQ(cudaDeviceSynchronize(), cudaSuccess);
  return device;
}

}  // namespace vki::test

#define VKI_SKIP_WITHOUT_CUDA()                                                           \
  do {                                                                                    \
    if (!::vki::test::cuda_present())                                                     \
      GTEST_SKIP() << "no CUDA device: cudaGetDeviceCount found none (GPU test skipped)"; \
  } while (0)
