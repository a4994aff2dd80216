// `vkinsitu info`: every Vulkan device with its UUID, driver, limits and the features vkinsitu
// uses, and which one `--device` would choose.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "util/error.hpp"
#include "vk/context.hpp"
#include "vk/device_select.hpp"
#ifdef VKINSITU_HAVE_CUDA
#include "cuda_interop/cuda_devices.hpp"
#endif

namespace vki::apps {
namespace {

nlohmann::json describe(const vk::DeviceInfo& d) {
  std::vector<std::string> missing = vk::missing_required_features(d);
  return {
      {"index", d.index},
      {"name", d.name},
      {"type", vk::device_type_name(d.type)},
      {"uuid", vk::uuid_string(d.uuid)},
      {"api_version", vk::api_version_string(d.api_version)},
      {"vendor_id", d.vendor_id},
      {"device_id", d.device_id},
      {"driver", d.driver_name},
      {"driver_info", d.driver_info},
      {"limits",
       {{"max_storage_buffer_range", d.max_storage_buffer_range},
        {"max_memory_allocation_size", d.max_memory_allocation_size},
        {"device_local_heap_bytes", d.device_local_heap_bytes},
        {"max_compute_work_group_count", d.max_compute_work_group_count},
        {"max_compute_work_group_invocations", d.max_compute_work_group_invocations},
        {"subgroup_size", d.subgroup_size},
        {"timestamp_period_ns", d.timestamp_period_ns}}},
      {"features",
       {{"shader_int64", d.shader_int64},
        {"buffer_int64_atomics", d.buffer_int64_atomics},
        {"timeline_semaphore", d.timeline_semaphore},
        {"buffer_device_address", d.buffer_device_address},
        {"scalar_block_layout", d.scalar_block_layout},
        {"timestamps", d.compute_queue_has_timestamps},
        {"compute_full_subgroups", d.compute_full_subgroups},
        {"external_memory_fd", d.external_memory_fd},
        {"external_semaphore_fd", d.external_semaphore_fd}}},
      {"usable", missing.empty()},
      {"missing", missing},
  };
}

// CUDA's view of the machine: which Vulkan device each CUDA device is (matched by UUID).
nlohmann::json cuda_view(const std::vector<vk::DeviceInfo>& vulkan) {
#ifdef VKINSITU_HAVE_CUDA
  cuda::CudaDevices found = cuda::cuda_devices();
  nlohmann::json out = {{"built_with_cuda", true}, {"devices", nlohmann::json::array()}};
  if (!found.unavailable_reason.empty()) out["unavailable"] = found.unavailable_reason;
  for (const auto& c : found.devices) {
    nlohmann::json match = nullptr;
    for (const auto& v : vulkan)
      if (std::equal(c.uuid.begin(), c.uuid.end(), v.uuid.begin())) match = v.index;
    out["devices"].push_back({{"index", c.index},
                              {"name", c.name},
                              {"uuid", vk::uuid_string(c.uuid)},
                              {"vulkan_device", match}});
  }
  return out;
#else
  (void)vulkan;
  return {{"built_with_cuda", false}};
#endif
}

const char* yes(bool b) { return b ? "yes" : "no"; }

void print_text(const std::vector<vk::DeviceInfo>& devices, long chosen) {
  for (const auto& d : devices) {
    std::vector<std::string> missing = vk::missing_required_features(d);
    std::printf("[%u] %s%s\n", d.index, d.name.c_str(),
                long(d.index) == chosen ? "   <- chosen" : "");
    std::printf("    type %s, Vulkan %s, driver %s %s\n", vk::device_type_name(d.type),
                vk::api_version_string(d.api_version).c_str(), d.driver_name.c_str(),
                d.driver_info.c_str());
    std::printf("    uuid %s\n", vk::uuid_string(d.uuid).c_str());
    std::printf(
        "    largest allocation %.1f MiB, storage buffer range %.1f MiB, local heap %.1f GiB\n",
        d.max_memory_allocation_size / 1048576.0, d.max_storage_buffer_range / 1048576.0,
        d.device_local_heap_bytes / 1073741824.0);
    std::printf(
        "    64-bit buffer atomics %s, timeline semaphores %s, device addresses %s, timestamps "
        "%s\n    subgroups of %u, full subgroups %s, external memory fd %s, external semaphore fd "
        "%s\n",
        yes(d.buffer_int64_atomics), yes(d.timeline_semaphore), yes(d.buffer_device_address),
        yes(d.compute_queue_has_timestamps), d.subgroup_size, yes(d.compute_full_subgroups),
        yes(d.external_memory_fd), yes(d.external_semaphore_fd));
    for (const auto& m : missing) std::printf("    unusable: lacks %s\n", m.c_str());
  }
}

}  // namespace

Run add_info_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("info", "List Vulkan devices, their limits and features");
  auto device = std::make_shared<std::string>("auto");
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--device", *device, "Device request to resolve: auto, gpu, cpu or an index")
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print one JSON object instead of text");
  return [device, json]() {
    std::vector<vk::DeviceInfo> devices = vk::enumerate_devices();
    long chosen = -1;
    std::string why_none;
    try {
      chosen = static_cast<long>(vk::select_device(devices, vk::device_request(*device)));
    } catch (const UsageError& e) {
      why_none = e.what();
    }
    if (*json) {
      nlohmann::json out = {{"devices", nlohmann::json::array()}};
      for (const auto& d : devices) out["devices"].push_back(describe(d));
      out["chosen"] = chosen >= 0 ? nlohmann::json(chosen) : nlohmann::json(nullptr);
      if (chosen < 0) out["error"] = why_none;
      out["cuda"] = cuda_view(devices);
      std::cout << out.dump(2) << "\n";
      if (chosen < 0) std::fprintf(stderr, "vkinsitu: error: %s\n", why_none.c_str());
    } else {
      print_text(devices, chosen);
      nlohmann::json cuda = cuda_view(devices);
      if (cuda["built_with_cuda"] && cuda.contains("unavailable"))
        std::printf("CUDA: %s\n", cuda["unavailable"].get<std::string>().c_str());
      else if (cuda["built_with_cuda"])
        for (const auto& c : cuda["devices"])
          std::printf("CUDA device %d: %s, uuid %s, Vulkan device %s\n", c["index"].get<int>(),
                      c["name"].get<std::string>().c_str(), c["uuid"].get<std::string>().c_str(),
                      c["vulkan_device"].dump().c_str());
      if (chosen < 0) std::fprintf(stderr, "vkinsitu: error: %s\n", why_none.c_str());
    }
    return chosen >= 0 ? 0 : 2;
  };
}

}  // namespace vki::apps
