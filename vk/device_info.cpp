#include "vk/device_info.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "vk/check.hpp"

namespace vki::vk {

std::vector<std::string> missing_required_features(const DeviceInfo& d) {
  std::vector<std::string> missing;
  if (d.api_version < VK_API_VERSION_1_2) missing.push_back("Vulkan 1.2");
  if (!d.has_compute_queue) missing.push_back("a compute queue");
  if (!d.shader_int64) missing.push_back("shaderInt64");
  if (!d.buffer_int64_atomics)
    missing.push_back("shaderBufferInt64Atomics (64-bit buffer atomics)");
  if (!d.timeline_semaphore) missing.push_back("timelineSemaphore");
  if (!d.buffer_device_address) missing.push_back("bufferDeviceAddress");
  if (!d.scalar_block_layout) missing.push_back("scalarBlockLayout");
  return missing;
}

bool full_subgroups_of(const DeviceInfo& device, uint32_t width) {
  return device.compute_full_subgroups && device.subgroup_size > 0 &&
         width % device.subgroup_size == 0;
}

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

std::string uuid_string(const std::array<uint8_t, VK_UUID_SIZE>& uuid) {
  std::string s;
  char byte[3];
  for (size_t i = 0; i < uuid.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
    std::snprintf(byte, sizeof byte, "%02x", uuid[i]);
    s += byte;
  }
  return s;
}

std::string api_version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

static bool has_extension(const std::vector<VkExtensionProperties>& extensions, const char* name) {
  for (const auto& e : extensions)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

DeviceInfo query_device_info(VkPhysicalDevice physical, uint32_t index) {
  DeviceInfo d;
  d.index = index;

  auto driver =
      make<VkPhysicalDeviceDriverProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES);
  auto id =
      make<VkPhysicalDeviceIDProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES, &driver);
  auto maintenance3 = make<VkPhysicalDeviceMaintenance3Properties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES, &id);
  auto subgroups = make<VkPhysicalDeviceSubgroupProperties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES, &maintenance3);
  auto props =
      make<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroups);
  vkGetPhysicalDeviceProperties2(physical, &props);
  const VkPhysicalDeviceLimits& limits = props.properties.limits;
  d.name = props.properties.deviceName;
  d.type = props.properties.deviceType;
  d.api_version = props.properties.apiVersion;
  d.vendor_id = props.properties.vendorID;
  d.device_id = props.properties.deviceID;
  std::memcpy(d.uuid.data(), id.deviceUUID, VK_UUID_SIZE);
  d.max_storage_buffer_range = limits.maxStorageBufferRange;
  d.max_memory_allocation_size = maintenance3.maxMemoryAllocationSize;
  for (int i = 0; i < 3; ++i)
    d.max_compute_work_group_count[i] = limits.maxComputeWorkGroupCount[i];
  d.max_compute_work_group_invocations = limits.maxComputeWorkGroupInvocations;
  d.max_compute_shared_memory = limits.maxComputeSharedMemorySize;
  d.max_push_constants_size = limits.maxPushConstantsSize;
  d.timestamp_period_ns = limits.timestampPeriod;
  d.subgroup_size = subgroups.subgroupSize;
  // Driver properties are core only from 1.2; older devices leave the strings empty.
  if (d.api_version >= VK_API_VERSION_1_2) {
    d.driver_name = driver.driverName;
    d.driver_info = driver.driverInfo;
  }

  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  for (uint32_t h = 0; h < memory.memoryHeapCount; ++h)
    if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      d.device_local_heap_bytes =
          std::max<uint64_t>(d.device_local_heap_bytes, memory.memoryHeaps[h].size);

  uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &family_count, families.data());
  for (const auto& f : families) {
    if (f.queueFlags & VK_QUEUE_COMPUTE_BIT) {
      d.has_compute_queue = true;
      d.compute_queue_has_timestamps = f.timestampValidBits > 0;
      break;
    }
  }

  uint32_t extension_count = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &extension_count, nullptr);
  std::vector<VkExtensionProperties> extensions(extension_count);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &extension_count, extensions.data());
  d.external_memory_fd = has_extension(extensions, VK_KHR_EXTERNAL_MEMORY_FD_EXTENSION_NAME);
  d.external_semaphore_fd = has_extension(extensions, VK_KHR_EXTERNAL_SEMAPHORE_FD_EXTENSION_NAME);

  if (d.api_version >= VK_API_VERSION_1_2) {
    // Subgroup size control: the instance asks for Vulkan 1.2, so through its extension.
    const bool size_control =
        has_extension(extensions, VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);
    auto sizes = make<VkPhysicalDeviceSubgroupSizeControlFeatures>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES);
    auto f12 = make<VkPhysicalDeviceVulkan12Features>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, size_control ? &sizes : nullptr);
    auto features =
        make<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12);
    vkGetPhysicalDeviceFeatures2(physical, &features);
    d.compute_full_subgroups = size_control && sizes.computeFullSubgroups;
    d.shader_int64 = features.features.shaderInt64;
    d.buffer_int64_atomics = f12.shaderBufferInt64Atomics;
    d.shared_int64_atomics = f12.shaderSharedInt64Atomics;
    d.timeline_semaphore = f12.timelineSemaphore;
    d.buffer_device_address = f12.bufferDeviceAddress;
    d.scalar_block_layout = f12.scalarBlockLayout;
  }

  return d;
}

}  // namespace vki::vk
