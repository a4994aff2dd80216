// The Vulkan device that shares memory with a CUDA device is the one with the same UUID (CUDA's
// cudaDeviceProp::uuid and Vulkan's VkPhysicalDeviceIDProperties::deviceUUID agree on NVIDIA).
// This gives the ContextOptions::device request that picks it; the Context then fails with every
// device's UUID listed if none matches.
#pragma once

#include <string>

#include "vk/device_info.hpp"

namespace vki::cuda {

// "uuid:<uuid of CUDA device `cuda_device`>", for vk::ContextOptions::device. Throws UsageError
// when CUDA has no such device.
std::string vulkan_device_request(int cuda_device = 0);

// Empty when the Vulkan device `vulkan` is CUDA device `cuda_device`'s GPU, otherwise which two
// they are (the CUDA combine shares the rendered keys with that device, so Vulkan must render
// there). Throws UsageError when CUDA has no such device.
std::string vulkan_device_mismatch(const vk::DeviceInfo& vulkan, int cuda_device);

// The number of CUDA devices, 0 when the runtime finds none (no driver, no GPU).
int cuda_device_count();

// Binds this process to a CUDA device by its local rank on the node (the launcher's
// OMPI_COMM_WORLD_LOCAL_RANK, MPI_LOCALRANKID or SLURM_LOCALID; 0 without one) modulo the device
// count, and makes it current: one rank per GPU when a node has as many GPUs as ranks, ranks
// sharing GPUs round-robin otherwise. Returns the device. Throws Error when CUDA has no device.
int bind_local_rank_device();

// The calling thread's current CUDA device, and making `device` current on the calling thread
// (the CUDA runtime keeps one per thread). Throw Error when CUDA fails.
int current_device();
void make_current(int device);

}  // namespace vki::cuda
