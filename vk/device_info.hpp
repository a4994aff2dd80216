// What vkinsitu needs to know about a Vulkan physical device, gathered once and kept as plain data
// so that device selection (device_select.hpp) and `vkinsitu info` work on descriptions, and can
// be tested with made-up devices on a machine without a GPU.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vki::vk {

struct DeviceInfo {
  uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  uint32_t vendor_id = 0;
  uint32_t device_id = 0;
  std::array<uint8_t, VK_UUID_SIZE> uuid{};
  std::string driver_name;
  std::string driver_info;

  // Limits that shape how big an image or particle buffer can be.
  uint64_t max_storage_buffer_range = 0;
  uint64_t max_memory_allocation_size = 0;
  uint64_t device_local_heap_bytes = 0;
  std::array<uint32_t, 3> max_compute_work_group_count{};
  uint32_t max_compute_work_group_invocations = 0;
  uint32_t max_push_constants_size = 0;
  double timestamp_period_ns = 0;
  bool compute_queue_has_timestamps = false;

  // Features: the first five are required, the external ones are needed only for CUDA interop.
  bool has_compute_queue = false;
  bool shader_int64 = false;
  bool buffer_int64_atomics = false;
  bool timeline_semaphore = false;
  bool buffer_device_address = false;
  bool scalar_block_layout = false;
  bool external_memory_fd = false;
  bool external_semaphore_fd = false;
  // Optional: 64-bit atomics on workgroup-shared memory and how much of it a workgroup may use
  // (the compute rasterizer's shared key tiles, render/compute_rasterizer.hpp).
  bool shared_int64_atomics = false;
  uint32_t max_compute_shared_memory = 0;
  // Optional: compute pipelines that require full subgroups (Vulkan 1.3's computeFullSubgroups),
  // possible for workgroups as wide as a multiple of subgroup_size (full_subgroups_of).
  uint32_t subgroup_size = 0;
  bool compute_full_subgroups = false;
};

// Whether a compute pipeline of workgroups `width` invocations wide may require full subgroups.
bool full_subgroups_of(const DeviceInfo& device, uint32_t width);

// Names of required features the device lacks; empty when the device is usable.
std::vector<std::string> missing_required_features(const DeviceInfo& device);

const char* device_type_name(VkPhysicalDeviceType type);
std::string uuid_string(const std::array<uint8_t, VK_UUID_SIZE>& uuid);
std::string api_version_string(uint32_t version);

DeviceInfo query_device_info(VkPhysicalDevice physical, uint32_t index);

}  // namespace vki::vk
