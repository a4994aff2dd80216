// CUDA devices as vkinsitu needs them: index, name and UUID, so that the Vulkan device CUDA
// shares memory with can be matched by UUID. This header has no CUDA types in it; only
// cuda_interop/ includes CUDA headers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vki::cuda {

struct CudaDevice {
  int index = 0;
  std::string name;
  std::array<uint8_t, 16> uuid{};
};

struct CudaDevices {
  std::vector<CudaDevice> devices;
  std::string unavailable_reason;  // set when the CUDA runtime found no usable device
};

CudaDevices cuda_devices();

}  // namespace vki::cuda
