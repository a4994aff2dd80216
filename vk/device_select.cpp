#include "vk/device_select.hpp"

#include <charconv>
#include <cstdlib>
#include <sstream>
#include <string_view>

#include "util/error.hpp"

namespace vki::vk {
namespace {

// Lower is preferred by "auto".
int auto_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

bool is_gpu(VkPhysicalDeviceType type) { return auto_rank(type) <= 2; }

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

}  // namespace

size_t select_device(const std::vector<DeviceInfo>& devices, const std::string& request) {
  VKI_REQUIRE(!devices.empty(), UsageError,
              "--device " << request
                          << ": no Vulkan device found (install mesa-vulkan-drivers for lavapipe, "
                             "or a GPU driver)");
  bool by_index = !request.empty() && request.find_first_not_of("0123456789") == std::string::npos;
  const std::string_view uuid_prefix = "uuid:";
  const bool by_uuid = request.starts_with(uuid_prefix);
  VKI_REQUIRE(by_index || by_uuid || request == "auto" || request == "gpu" || request == "cpu",
              UsageError,
              "--device " << request << ": expected auto, gpu, cpu, uuid:<uuid> or a device index");
  size_t wanted_index = 0;
  if (by_index) {
    auto [end, ec] = std::from_chars(request.data(), request.data() + request.size(), wanted_index);
    VKI_REQUIRE(ec == std::errc() && wanted_index < devices.size(), UsageError,
                "--device " << request << ": no device with that index (there are "
                            << devices.size() << ")");
  }

  std::ostringstream reasons;
  size_t best = devices.size();
  for (size_t i = 0; i < devices.size(); ++i) {
    const DeviceInfo& d = devices[i];
    std::string rejected;
    std::vector<std::string> missing = missing_required_features(d);
    if (by_index && i != wanted_index)
      rejected = "not the requested index";
    else if (by_uuid && uuid_string(d.uuid) != request.substr(uuid_prefix.size()))
      rejected = "UUID " + uuid_string(d.uuid) + " differs";
    else if (!missing.empty())
      rejected = "lacks " + join(missing);
    else if (request == "gpu" && !is_gpu(d.type))
      rejected = "not a GPU";
    else if (request == "cpu" && d.type != VK_PHYSICAL_DEVICE_TYPE_CPU)
      rejected = "not a CPU implementation";
    if (!rejected.empty()) {
      reasons << "\n  [" << i << "] " << d.name << " (" << device_type_name(d.type)
              << "): " << rejected;
      continue;
    }
    if (best == devices.size() || auto_rank(d.type) < auto_rank(devices[best].type)) best = i;
  }
  VKI_REQUIRE(best < devices.size(), UsageError,
              "--device " << request << ": no suitable Vulkan device." << reasons.str());
  return best;
}

std::string device_request(const std::string& flag_value) {
  if (flag_value != "auto") return flag_value;
  const char* env = std::getenv("VKINSITU_DEVICE");
  return env && *env ? std::string(env) : flag_value;
}

}  // namespace vki::vk
