// Vulkan device selection by UUID ("uuid:<uuid>", what cuda_interop asks for) on made-up
// devices: no GPU needed.
#include <gtest/gtest.h>

#include "util/error.hpp"
#include "vk/device_select.hpp"

namespace vki::vk {
namespace {

DeviceInfo device(const char* name, uint8_t uuid_byte) {
  DeviceInfo d;
  d.name = name;
  d.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  d.api_version = VK_API_VERSION_1_3;
  d.has_compute_queue = d.shader_int64 = d.buffer_int64_atomics = d.timeline_semaphore =
      d.buffer_device_address = d.scalar_block_layout = true;
  d.uuid.fill(uuid_byte);
  return d;
}

TEST(VulkanByUuid, PicksTheDeviceWithThatUuid) {
  const std::vector<DeviceInfo> devices{device("GPU A", 0xaa), device("GPU B", 0xbb)};
  EXPECT_EQ(select_device(devices, "uuid:" + uuid_string(devices[1].uuid)), 1u);
  EXPECT_EQ(select_device(devices, "uuid:" + uuid_string(devices[0].uuid)), 0u);
}

TEST(VulkanByUuid, NoMatchListsEveryDeviceUuid) {
  const std::vector<DeviceInfo> devices{device("GPU A", 0xaa), device("GPU B", 0xbb)};
  try {
    select_device(devices, "uuid:00000000-0000-0000-0000-000000000000");
    FAIL() << "a UUID no device has was accepted";
  } catch (const UsageError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no suitable Vulkan device"), std::string::npos) << message;
    EXPECT_NE(message.find(uuid_string(devices[0].uuid)), std::string::npos) << message;
    EXPECT_NE(message.find(uuid_string(devices[1].uuid)), std::string::npos) << message;
  }
}

TEST(VulkanByUuid, MatchingDeviceStillNeedsTheRequiredFeatures) {
  DeviceInfo lacking = device("old GPU", 0xcc);
  lacking.buffer_int64_atomics = false;
  EXPECT_THROW(select_device({lacking}, "uuid:" + uuid_string(lacking.uuid)), UsageError);
}

}  // namespace
}  // namespace vki::vk
