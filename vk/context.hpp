// The headless Vulkan context: an instance with no surface or window extension, the chosen
// device with the features vkinsitu uses (64-bit buffer atomics, timeline semaphores, buffer
// device addresses, scalar block layout, external memory where present), one compute queue, and
// blocking submission ordered by a timeline semaphore. With validation on, the Khronos
// validation layer reports through a messenger that counts every message, so a test can fail on
// the first one.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "vk/device_info.hpp"

namespace vki::vk {

class ComputePipeline;

struct ContextOptions {
  std::string device = "auto";  // see device_select.hpp; VKINSITU_DEVICE overrides "auto"
  bool validation = false;      // also switched on by VKINSITU_VALIDATION=1
  // Compute pipelines keep the driver's statistics of their code (registers, instructions:
  // ComputePipeline::statistics) where the device reports them
  // (VK_KHR_pipeline_executable_properties: NVIDIA's driver does, lavapipe 22.3 does not).
  bool pipeline_statistics = false;
};

// Every physical device the loader sees, described. Needs no device to be created.
std::vector<DeviceInfo> enumerate_devices();

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkDevice device() const { return device_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }
  bool validation_enabled() const { return messenger_ != VK_NULL_HANDLE; }
  // Dynamic rendering and vertex/fragment stores and atomics are enabled (the graphics renderer).
  bool graphics_renderer_supported() const { return graphics_renderer_; }

  // ContextOptions::pipeline_statistics was asked for and the device reports them.
  bool pipeline_statistics_enabled() const { return pipeline_statistics_; }

  // Validation messages (warnings and errors) seen so far.
  uint64_t validation_messages() const { return validation_messages_.load(); }

  // Records commands into a fresh command buffer, submits it, and waits for it to finish.
  // Thread-safe: virtual ranks of the local transport share one context.
  void submit_and_wait(const std::function<void(VkCommandBuffer)>& record);

  // The compute pipeline of an embedded shader, created on first use and shared by every user
  // of this context (pipeline creation compiles the shader: on lavapipe that costs milliseconds).
  // `specialization` gives the shader's 32-bit specialization constants 0, 1, ... in order;
  // `full_subgroups`: see ComputePipeline (a shader is always asked for the same way).
  const ComputePipeline& pipeline(std::span<const uint32_t> spirv, uint32_t push_constant_bytes,
                                  std::vector<uint32_t> specialization = {},
                                  bool full_subgroups = false);
  // Every pipeline pipeline() has created (each knows its specialization constants).
  std::vector<const ComputePipeline*> pipelines() const;

 private:
  void release();
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkSemaphore submit_timeline_ = VK_NULL_HANDLE;
  uint64_t submit_value_ = 0;
  std::mutex submit_mutex_;             // the command pool and queue need external synchronization
  mutable std::mutex pipelines_mutex_;  // pipelines() reads under it too
  std::map<std::pair<const uint32_t*, std::vector<uint32_t>>, std::unique_ptr<ComputePipeline>>
      pipelines_;
  DeviceInfo info_;
  VkPhysicalDeviceMemoryProperties memory_{};
  bool graphics_renderer_ = false;
  bool pipeline_statistics_ = false;
  std::atomic<uint64_t> validation_messages_{0};
};

}  // namespace vki::vk
