#include <cuda_runtime.h>

#include <cstring>

#include "cuda_interop/cuda_devices.hpp"

namespace vki::cuda {

CudaDevices cuda_devices() {
  CudaDevices result;
  int count = 0;
  cudaError_t err = cudaGetDeviceCount(&count);
  if (err != cudaSuccess) {
    result.unavailable_reason = cudaGetErrorString(err);
    return result;
  }
  for (int i = 0; i < count; ++i) {
    cudaDeviceProp prop;
    if (cudaGetDeviceProperties(&prop, i) != cudaSuccess) continue;
    CudaDevice d;
    d.index = i;
    d.name = prop.name;
    std::memcpy(d.uuid.data(), prop.uuid.bytes, d.uuid.size());
    result.devices.push_back(d);
  }
  return result;
}

}  // namespace vki::cuda
