#include "vk/timestamps.hpp"

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {

Timestamps::Timestamps(Context& context, uint32_t capacity)
    : context_(context), capacity_(capacity), period_ns_(context.info().timestamp_period_ns) {
  if (!context.info().compute_queue_has_timestamps || period_ns_ <= 0) return;
  auto info = make<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = capacity;
  check(vkCreateQueryPool(context.device(), &info, nullptr, &pool_), "vkCreateQueryPool");
}

Timestamps::~Timestamps() {
  if (pool_) vkDestroyQueryPool(context_.device(), pool_, nullptr);
}

void Timestamps::reset(VkCommandBuffer cb) {
  if (pool_) vkCmdResetQueryPool(cb, pool_, 0, capacity_);
}

void Timestamps::write(VkCommandBuffer cb, uint32_t slot) {
  if (pool_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, slot);
}

std::optional<double> Timestamps::elapsed_ms(uint32_t from, uint32_t to) const {
  if (!pool_) return std::nullopt;
  uint64_t a = 0, b = 0;
  VkQueryResultFlags flags = VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT;
  check(vkGetQueryPoolResults(context_.device(), pool_, from, 1, sizeof a, &a, sizeof a, flags),
        "vkGetQueryPoolResults");
  check(vkGetQueryPoolResults(context_.device(), pool_, to, 1, sizeof b, &b, sizeof b, flags),
        "vkGetQueryPoolResults");
  return static_cast<double>(b - a) * period_ns_ * 1e-6;
}

}  // namespace vki::vk
