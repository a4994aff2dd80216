#include "cuda_interop/vulkan_device.hpp"

#include <algorithm>
#include <cstdlib>

#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/cuda_devices.hpp"
#include "util/error.hpp"
#include "vk/device_info.hpp"

namespace vki::cuda {

std::string vulkan_device_request(int cuda_device) {
  const CudaDevices found = cuda_devices();
  VKI_REQUIRE(cuda_device >= 0 && static_cast<size_t>(cuda_device) < found.devices.size(),
              UsageError,
              "CUDA device " << cuda_device << " does not exist (CUDA sees " << found.devices.size()
                             << " devices" << (found.unavailable_reason.empty() ? "" : ": ")
                             << found.unavailable_reason << ")");
  return "uuid:" + vk::uuid_string(found.devices[static_cast<size_t>(cuda_device)].uuid);
}

std::string vulkan_device_mismatch(const vk::DeviceInfo& vulkan, int cuda_device) {
  const std::string cuda = vulkan_device_request(cuda_device);
  const std::string mine = "uuid:" + vk::uuid_string(vulkan.uuid);
  if (mine == cuda) return "";
  return "Vulkan renders on " + vulkan.name + " (" + mine + "), which is not CUDA device " +
         std::to_string(cuda_device) + " (" + cuda + ")";
}

int cuda_device_count() { return static_cast<int>(cuda_devices().devices.size()); }

int bind_local_rank_device() {
  int local = 0;
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_RANK", "MPI_LOCALRANKID", "SLURM_LOCALID"}) {
    if (const char* value = std::getenv(name)) {
      local = std::atoi(value);
      break;
    }
  }
  const int count = cuda_device_count();
  VKI_REQUIRE(count > 0, Error, "no CUDA device to bind local rank " << local << " to");
  const int device = std::max(local, 0) % count;
  VKI_CUDA_CHECK(cudaSetDevice(device));
  return device;
}

int current_device() {
  int device = 0;
  VKI_CUDA_CHECK(cudaGetDevice(&device));
  return device;
}

void make_current(int device) { VKI_CUDA_CHECK(cudaSetDevice(device)); }

}  // namespace vki::cuda
