#include "vk/timeline.hpp"

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {

TimelineSemaphore::TimelineSemaphore(Context& context, uint64_t initial_value, bool exportable)
    : context_(context), exportable_(exportable) {
  VKI_REQUIRE(!exportable || context.info().external_semaphore_fd, Error,
              "exportable semaphores need VK_KHR_external_semaphore_fd, which "
                  << context.info().name << " lacks");
  auto export_info =
      make<VkExportSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_EXPORT_SEMAPHORE_CREATE_INFO);
  export_info.handleTypes = VK_EXTERNAL_SEMAPHORE_HANDLE_TYPE_OPAQUE_FD_BIT;
  auto type = make<VkSemaphoreTypeCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO,
                                              exportable ? &export_info : nullptr);
  type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  type.initialValue = initial_value;
  auto info = make<VkSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type);
  check(vkCreateSemaphore(context.device(), &info, nullptr, &semaphore_), "vkCreateSemaphore");
}

TimelineSemaphore::~TimelineSemaphore() {
  vkDestroySemaphore(context_.device(), semaphore_, nullptr);
}

uint64_t TimelineSemaphore::value() const {
  uint64_t v = 0;
  check(vkGetSemaphoreCounterValue(context_.device(), semaphore_, &v),
        "vkGetSemaphoreCounterValue");
  return v;
}

void TimelineSemaphore::signal(uint64_t value) {
  auto info = make<VkSemaphoreSignalInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO);
  info.semaphore = semaphore_;
  info.value = value;
  check(vkSignalSemaphore(context_.device(), &info), "vkSignalSemaphore");
}

bool TimelineSemaphore::wait(uint64_t value, uint64_t timeout_ns) const {
  auto info = make<VkSemaphoreWaitInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO);
  info.semaphoreCount = 1;
  info.pSemaphores = &semaphore_;
  info.pValues = &value;
  VkResult r = vkWaitSemaphores(context_.device(), &info, timeout_ns);
  if (r == VK_TIMEOUT) return false;
  check(r, "vkWaitSemaphores");
  return true;
}

int TimelineSemaphore::export_fd() const {
  VKI_REQUIRE(exportable_, Error, "semaphore was not created exportable");
  auto get_fd = reinterpret_cast<PFN_vkGetSemaphoreFdKHR>(
      vkGetDeviceProcAddr(context_.device(), "vkGetSemaphoreFdKHR"));
  VKI_REQUIRE(get_fd, Error, "vkGetSemaphoreFdKHR is not available");
  auto info = make<VkSemaphoreGetFdInfoKHR>(VK_STRUCTURE_TYPE_SEMAPHORE_GET_FD_INFO_KHR);
  info.semaphore = semaphore_;
  info.handleType = VK_EXTERNAL_SEMAPHORE_HANDLE_TYPE_OPAQUE_FD_BIT;
  int fd = -1;
  check(get_fd(context_.device(), &info, &fd), "vkGetSemaphoreFdKHR");
  return fd;
}

}  // namespace vki::vk
