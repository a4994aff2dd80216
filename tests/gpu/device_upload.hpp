// Fresh device memory holding a host vector, landed before this returns: shared by the GPU tests
// (which report through gtest) and the GPU benchmarks (which are not gtest binaries).
#pragma once

#include <cuda_runtime.h>

#include <algorithm>
#include <vector>

namespace vki::test {

// A cudaMemcpy from pageable memory may return before its DMA reaches the device, and the code
// under test works on non-blocking streams, which do not wait for the legacy default stream:
// without the device synchronization its kernels could read the memory before the copy lands (a
// combine test failed so when other processes loaded the GPU). `*device` is null on failure.
template <class T>
cudaError_t copy_to_new_device_memory(const std::vector<T>& host, T** device) {
  *device = nullptr;
  cudaError_t result = cudaMalloc(device, std::max<size_t>(host.size(), 1) * sizeof(T));
  if (result != cudaSuccess) return result;
  result = cudaMemcpy(*device, host.data(), host.size() * sizeof(T), cudaMemcpyHostToDevice);
  if (result == cudaSuccess) result = cudaDeviceSynchronize();
  if (result != cudaSuccess) {
    cudaFree(*device);
    *device = nullptr;
  }
  return result;
}

}  // namespace vki::test
