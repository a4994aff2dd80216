// GPU timestamp queries for per-stage timing: write a timestamp after each stage, read the
// differences in milliseconds once the work has finished. Where the queue has no timestamps the
// readings are absent (std::nullopt), never invented.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace vki::vk {

class Context;

class Timestamps {
 public:
  Timestamps(Context& context, uint32_t capacity);
  ~Timestamps();
  Timestamps(const Timestamps&) = delete;
  Timestamps& operator=(const Timestamps&) = delete;

  bool supported() const { return pool_ != VK_NULL_HANDLE; }
  void reset(VkCommandBuffer cb);
  // Records timestamp `slot` once all earlier commands have completed.
  void write(VkCommandBuffer cb, uint32_t slot);
  // Milliseconds between slot `from` and slot `to`, after the commands have finished.
  std::optional<double> elapsed_ms(uint32_t from, uint32_t to) const;

 private:
  Context& context_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t capacity_;
  double period_ns_;
};

}  // namespace vki::vk
