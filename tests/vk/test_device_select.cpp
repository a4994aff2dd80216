// Device selection rules on made-up devices: no GPU needed.
#include <gtest/gtest.h>

#include "util/error.hpp"
#include "vk/device_select.hpp"

namespace vki::vk {
namespace {

DeviceInfo device(const char* name, VkPhysicalDeviceType type) {
  DeviceInfo d;
  d.name = name;
  d.type = type;
  d.api_version = VK_API_VERSION_1_3;
  d.has_compute_queue = d.shader_int64 = d.buffer_int64_atomics = d.timeline_semaphore =
      d.buffer_device_address = d.scalar_block_layout = true;
  return d;
}

const DeviceInfo kLavapipe = device("llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU);
const DeviceInfo kH100 = device("NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU);
const DeviceInfo kIntegrated = device("iGPU", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU);

std::string error_of(const std::vector<DeviceInfo>& devices, const std::string& request) {
  try {
    select_device(devices, request);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(DeviceSelect, AutoPrefersDiscreteThenIntegratedThenCpu) {
  EXPECT_EQ(select_device({kLavapipe, kH100}, "auto"), 1u);
  EXPECT_EQ(select_device({kLavapipe, kIntegrated}, "auto"), 1u);
  EXPECT_EQ(select_device({kIntegrated, kH100, kLavapipe}, "auto"), 1u);
  EXPECT_EQ(select_device({kLavapipe}, "auto"), 0u);
}

TEST(DeviceSelect, GpuAndCpuRequests) {
  EXPECT_EQ(select_device({kLavapipe, kH100}, "gpu"), 1u);
  EXPECT_EQ(select_device({kH100, kLavapipe}, "cpu"), 1u);
  std::string why = error_of({kLavapipe}, "gpu");
  EXPECT_NE(why.find("not a GPU"), std::string::npos) << why;
  EXPECT_NE(why.find("llvmpipe"), std::string::npos) << why;
}

TEST(DeviceSelect, ByIndex) {
  EXPECT_EQ(select_device({kH100, kLavapipe}, "1"), 1u);
  EXPECT_NE(error_of({kH100}, "3").find("no device with that index"), std::string::npos);
}

TEST(DeviceSelect, DeviceLackingAFeatureIsRejectedWithItsName) {
  DeviceInfo old = device("old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU);
  old.buffer_int64_atomics = false;
  EXPECT_EQ(select_device({old, kLavapipe}, "auto"), 1u);
  std::string why = error_of({old}, "auto");
  EXPECT_NE(why.find("shaderBufferInt64Atomics"), std::string::npos) << why;
  EXPECT_NE(why.find("old GPU"), std::string::npos) << why;
  why = error_of({old}, "0");
  EXPECT_NE(why.find("shaderBufferInt64Atomics"), std::string::npos) << why;
}

TEST(DeviceSelect, MissingFeaturesAreNamed) {
  DeviceInfo d;
  std::vector<std::string> missing = missing_required_features(d);
  EXPECT_EQ(missing.size(), 7u);
  EXPECT_TRUE(missing_required_features(kH100).empty());
}

TEST(DeviceSelect, BadRequestsAndNoDevices) {
  EXPECT_NE(error_of({kH100}, "fastest").find("expected auto, gpu, cpu"), std::string::npos);
  EXPECT_NE(error_of({}, "auto").find("no Vulkan device"), std::string::npos);
  EXPECT_NE(error_of({kH100}, "-1").find("expected auto"), std::string::npos);
}

TEST(DeviceSelect, EnvironmentOverridesOnlyAuto) {
  setenv("VKINSITU_DEVICE", "cpu", 1);
  EXPECT_EQ(device_request("auto"), "cpu");
  EXPECT_EQ(device_request("gpu"), "gpu");
  unsetenv("VKINSITU_DEVICE");
  EXPECT_EQ(device_request("auto"), "auto");
}

TEST(DeviceSelect, UuidFormatting) {
  std::array<uint8_t, VK_UUID_SIZE> uuid{};
  for (int i = 0; i < 16; ++i) uuid[i] = static_cast<uint8_t>(i * 17);
  EXPECT_EQ(uuid_string(uuid), "00112233-4455-6677-8899-aabbccddeeff");
}

}  // namespace
}  // namespace vki::vk
