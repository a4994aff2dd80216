// Chooses the Vulkan device to run on from plain descriptions (DeviceInfo), so the rules are
// testable without any device. Requests: "auto" (a discrete GPU, else an integrated or virtual
// GPU, else a CPU implementation such as lavapipe), "gpu" (any GPU, never the CPU), "cpu"
// (a CPU implementation), a decimal index into the device list, or "uuid:<uuid>" (the device
// with that UUID as `vkinsitu info` prints it: the Vulkan device CUDA shares memory with, see
// cuda_interop/vulkan_device.hpp). A device lacking a required feature is never chosen; when
// nothing fits, the UsageError lists every device and why it was rejected.
#pragma once

#include <string>
#include <vector>

#include "vk/device_info.hpp"

namespace vki::vk {

// Returns the position in `devices` of the chosen device, or throws UsageError.
size_t select_device(const std::vector<DeviceInfo>& devices, const std::string& request);

// The request from --device, or from VKINSITU_DEVICE when the flag is "auto" and the variable set.
std::string device_request(const std::string& flag_value);

}  // namespace vki::vk
