#include "vk/context.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "vk/check.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/device_select.hpp"

namespace vki::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && std::strcmp(v, "") != 0 && std::strcmp(v, "0") != 0;
}

bool layer_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

// Sanitizer builds only: keeps lavapipe mapped until the process exits. The loader unloads the
// driver with the last instance, and LeakSanitizer, which runs at exit, then reports lavapipe's
// global allocations (still reachable while it is mapped; Mesa 22.3.6-1+deb12u2) as leaks from
// an unknown module, failing every Vulkan test. Our own leaks are still reported.
void keep_lavapipe_mapped() {
#ifdef VKINSITU_SANITIZE
  static void* const lavapipe = dlopen("libvulkan_lvp.so", RTLD_NOW | RTLD_NODELETE);
  (void)lavapipe;
#endif
}

VkInstance create_instance(bool validation) {
  keep_lavapipe_mapped();
  auto app = make<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "vkinsitu";
  app.pEngineName = "vkinsitu";
  app.apiVersion = VK_API_VERSION_1_2;
  std::vector<const char*> layers, extensions;
  if (validation) {
    VKI_REQUIRE(layer_available(kValidationLayer), Error,
                "validation requested but "
                    << kValidationLayer << " is not installed (Debian: vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  auto info = make<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult r = vkCreateInstance(&info, nullptr, &instance);
  VKI_REQUIRE(r != VK_ERROR_INCOMPATIBLE_DRIVER, Error,
              "no Vulkan 1.2 driver found (install mesa-vulkan-drivers for lavapipe, or a GPU "
              "driver; on a GPU machine set VK_DRIVER_FILES to its ICD json)");
  check(r, "vkCreateInstance");
  return instance;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
  return devices;
}

bool has_device_extension(VkPhysicalDevice physical, const char* name) {
  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, extensions.data());
  for (const auto& e : extensions)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

// The graphics renderer needs dynamic rendering (an extension, since the instance targets Vulkan
// 1.2) and shader stores and atomics in the vertex and fragment stages; it is optional.
bool supports_graphics_renderer(VkPhysicalDevice physical) {
  if (!has_device_extension(physical, VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME)) return false;
  auto dynamic = make<VkPhysicalDeviceDynamicRenderingFeaturesKHR>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR);
  auto features =
      make<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &dynamic);
  vkGetPhysicalDeviceFeatures2(physical, &features);
  return dynamic.dynamicRendering && features.features.fragmentStoresAndAtomics &&
         features.features.vertexPipelineStoresAndAtomics;
}

bool supports_pipeline_statistics(VkPhysicalDevice physical) {
  if (!has_device_extension(physical, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME))
    return false;
  auto executable = make<VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR);
  auto features =
      make<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &executable);
  vkGetPhysicalDeviceFeatures2(physical, &features);
  return executable.pipelineExecutableInfo;
}

std::vector<DeviceInfo> describe(const std::vector<VkPhysicalDevice>& devices) {
  std::vector<DeviceInfo> infos;
  for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(query_device_info(devices[i], i));
  return infos;
}

}  // namespace

std::vector<DeviceInfo> enumerate_devices() {
  VkInstance instance = create_instance(false);
  std::vector<DeviceInfo> infos;
  try {
    infos = describe(physical_devices(instance));
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return infos;
}

Context::Context(const ContextOptions& options) {
  bool validation = options.validation || env_flag("VKINSITU_VALIDATION");
  instance_ = create_instance(validation);
  try {
    if (validation) {
      auto info = make<VkDebugUtilsMessengerCreateInfoEXT>(
          VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
      info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      info.pfnUserCallback = &Context::on_validation_message;
      info.pUserData = this;
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      VKI_REQUIRE(create, Error, "vkCreateDebugUtilsMessengerEXT is not available");
      check(create(instance_, &info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }

    std::vector<VkPhysicalDevice> physicals = physical_devices(instance_);
    std::vector<DeviceInfo> infos = describe(physicals);
    size_t chosen = select_device(infos, device_request(options.device));
    physical_ = physicals[chosen];
    info_ = infos[chosen];
    vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

    uint32_t family_count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &family_count, families.data());
    // Prefer a compute queue that also does graphics: the graphics renderer shares it.
    queue_family_ = family_count;
    for (uint32_t f = 0; f < family_count && queue_family_ == family_count; ++f)
      if ((families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) &&
          (families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT))
        queue_family_ = f;
    for (uint32_t f = 0; f < family_count && queue_family_ == family_count; ++f)
      if (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) queue_family_ = f;

    float priority = 1.0f;
    auto queue_info = make<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    auto f12 = make<VkPhysicalDeviceVulkan12Features>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    f12.shaderBufferInt64Atomics = VK_TRUE;
    f12.shaderSharedInt64Atomics = info_.shared_int64_atomics;
    f12.timelineSemaphore = VK_TRUE;
    f12.bufferDeviceAddress = VK_TRUE;
    f12.scalarBlockLayout = VK_TRUE;
    graphics_renderer_ = supports_graphics_renderer(physical_);
    auto dynamic = make<VkPhysicalDeviceDynamicRenderingFeaturesKHR>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR);
    dynamic.dynamicRendering = VK_TRUE;
    if (graphics_renderer_) f12.pNext = &dynamic;
    pipeline_statistics_ = options.pipeline_statistics && supports_pipeline_statistics(physical_);
    auto executable = make<VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR, f12.pNext);
    executable.pipelineExecutableInfo = VK_TRUE;
    if (pipeline_statistics_) f12.pNext = &executable;
    // Pipelines that require full subgroups (DeviceInfo::compute_full_subgroups).
    auto sizes = make<VkPhysicalDeviceSubgroupSizeControlFeatures>(
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_FEATURES, f12.pNext);
    sizes.computeFullSubgroups = VK_TRUE;
    if (info_.compute_full_subgroups) f12.pNext = &sizes;
    auto features =
        make<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12);
    features.features.shaderInt64 = VK_TRUE;
    features.features.fragmentStoresAndAtomics = graphics_renderer_;
    features.features.vertexPipelineStoresAndAtomics = graphics_renderer_;

    std::vector<const char*> extensions;
    if (info_.external_memory_fd) extensions.push_back(VK_KHR_EXTERNAL_MEMORY_FD_EXTENSION_NAME);
    if (info_.external_semaphore_fd)
      extensions.push_back(VK_KHR_EXTERNAL_SEMAPHORE_FD_EXTENSION_NAME);
    if (graphics_renderer_) extensions.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
    if (pipeline_statistics_)
      extensions.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
    if (info_.compute_full_subgroups)
      extensions.push_back(VK_EXT_SUBGROUP_SIZE_CONTROL_EXTENSION_NAME);

    auto device_info = make<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features);
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    device_info.ppEnabledExtensionNames = extensions.data();
    check(vkCreateDevice(physical_, &device_info, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    auto pool_info = make<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = queue_family_;
    check(vkCreateCommandPool(device_, &pool_info, nullptr, &command_pool_), "vkCreateCommandPool");

    auto type_info = make<VkSemaphoreTypeCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO);
    type_info.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    auto semaphore_info =
        make<VkSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type_info);
    check(vkCreateSemaphore(device_, &semaphore_info, nullptr, &submit_timeline_),
          "vkCreateSemaphore");
  } catch (...) {
    release();
    throw;
  }
}

Context::~Context() { release(); }

const ComputePipeline& Context::pipeline(std::span<const uint32_t> spirv,
                                         uint32_t push_constant_bytes,
                                         std::vector<uint32_t> specialization,
                                         bool full_subgroups) {
  std::lock_guard lock(pipelines_mutex_);
  std::unique_ptr<ComputePipeline>& slot = pipelines_[{spirv.data(), specialization}];
  if (!slot)
    slot = std::make_unique<ComputePipeline>(*this, spirv, push_constant_bytes, specialization,
                                             full_subgroups);
  return *slot;
}

std::vector<const ComputePipeline*> Context::pipelines() const {
  std::lock_guard lock(pipelines_mutex_);
  std::vector<const ComputePipeline*> created;
  for (const auto& [key, pipeline] : pipelines_) created.push_back(pipeline.get());
  return created;
}

void Context::release() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    pipelines_.clear();
    if (submit_timeline_) vkDestroySemaphore(device_, submit_timeline_, nullptr);
    if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

void Context::submit_and_wait(const std::function<void(VkCommandBuffer)>& record) {
  std::lock_guard lock(submit_mutex_);
  auto alloc = make<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  alloc.commandPool = command_pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cb = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(device_, &alloc, &cb), "vkAllocateCommandBuffers");
  auto free_buffer = [&](VkCommandBuffer*) {
    vkFreeCommandBuffers(device_, command_pool_, 1, &cb);
  };
  std::unique_ptr<VkCommandBuffer, decltype(free_buffer)> guard(&cb, free_buffer);

  auto begin = make<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cb, &begin), "vkBeginCommandBuffer");
  record(cb);
  check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");

  uint64_t signal = ++submit_value_;
  auto timeline =
      make<VkTimelineSemaphoreSubmitInfo>(VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO);
  timeline.signalSemaphoreValueCount = 1;
  timeline.pSignalSemaphoreValues = &signal;
  auto submit = make<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO, &timeline);
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cb;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &submit_timeline_;
  check(vkQueueSubmit(queue_, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");

  auto wait = make<VkSemaphoreWaitInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO);
  wait.semaphoreCount = 1;
  wait.pSemaphores = &submit_timeline_;
  wait.pValues = &signal;
  check(vkWaitSemaphores(device_, &wait, UINT64_MAX), "vkWaitSemaphores");
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  static_cast<Context*>(self)->validation_messages_++;
  std::fprintf(stderr, "vkinsitu: validation %s: %s\n",
               severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning",
               data->pMessage);
  return VK_FALSE;
}

}  // namespace vki::vk
