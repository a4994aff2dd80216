// Shared by the GPU tests: skip (never pass) without a CUDA device, and the Vulkan context on the
// device CUDA uses, found by UUID, with the validation layer on.
#pragma once

#include <gtest/gtest.h>

#include "cuda_interop/vulkan_device.hpp"
#include "vk/context.hpp"

namespace vki::test {

inline bool cuda_present() { return cuda::cuda_device_count() > 0; }

inline vk::Context& cuda_vulkan_context() {
  static vk::Context context(vk::ContextOptions{cuda::vulkan_device_request(0), true});
  return context;
}

}  // namespace vki::test

#define VKI_SKIP_WITHOUT_CUDA()                                                           \
  do {                                                                                    \
    if (!::vki::test::cuda_present())                                                     \
      GTEST_SKIP() << "no CUDA device: cudaGetDeviceCount found none (GPU test skipped)"; \
  } while (0)
