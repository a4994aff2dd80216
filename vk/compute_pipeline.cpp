#include "vk/compute_pipeline.hpp"

#include <algorithm>
#include <vector>

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {

ComputePipeline::ComputePipeline(Context& context, std::span<const uint32_t> spirv,
                                 uint32_t push_constant_bytes,
                                 std::span<const uint32_t> specialization)
    : context_(context), push_constant_bytes_(push_constant_bytes), spirv_(spirv) {
  VkDevice device = context.device();
  VkShaderModule module = VK_NULL_HANDLE;
  try {
    auto module_info = make<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
    module_info.codeSize = spirv.size_bytes();
    module_info.pCode = spirv.data();
    check(vkCreateShaderModule(device, &module_info, nullptr, &module), "vkCreateShaderModule");

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
    auto layout_info =
        make<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    layout_info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_),
          "vkCreatePipelineLayout");

    auto info = make<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t id = 0; id < specialization.size(); ++id)
      entries.push_back({id, id * 4u, sizeof(uint32_t)});
    const VkSpecializationInfo constants{static_cast<uint32_t>(entries.size()), entries.data(),
                                         specialization.size_bytes(), specialization.data()};
    if (!specialization.empty()) info.stage.pSpecializationInfo = &constants;
    info.layout = layout_;
    check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
          "vkCreateComputePipelines");
  } catch (...) {
    if (module) vkDestroyShaderModule(device, module, nullptr);
    release();
    throw;
  }
  vkDestroyShaderModule(device, module, nullptr);
}

ComputePipeline::~ComputePipeline() { release(); }

void ComputePipeline::release() {
  VkDevice device = context_.device();
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
}

void ComputePipeline::dispatch(VkCommandBuffer cb, const void* constants, uint32_t groups_x,
                               uint32_t groups_y, uint32_t groups_z) const {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  if (push_constant_bytes_)
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes_,
                       constants);
  if (groups_x && groups_y && groups_z) vkCmdDispatch(cb, groups_x, groups_y, groups_z);
}

Grid grid_for(uint64_t groups, uint32_t max_per_dimension) {
  if (groups == 0) return {0, 0};
  uint64_t y = (groups + max_per_dimension - 1) / max_per_dimension;
  VKI_REQUIRE(y <= max_per_dimension, Error,
              "dispatch of " << groups << " workgroups exceeds the device's grid");
  uint64_t x = (groups + y - 1) / y;
  return {static_cast<uint32_t>(x), static_cast<uint32_t>(y)};
}

}  // namespace vki::vk
