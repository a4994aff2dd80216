#include "vk/compute_pipeline.hpp"

#include <algorithm>
#include <vector>

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {

ComputePipeline::ComputePipeline(Context& context, std::span<const uint32_t> spirv,
                                 uint32_t push_constant_bytes,
                                 std::span<const uint32_t> specialization, bool full_subgroups)
    : context_(context),
      push_constant_bytes_(push_constant_bytes),
      spirv_(spirv),
      specialization_(specialization.begin(), specialization.end()) {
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
    if (full_subgroups) {
      if (!context.info().compute_full_subgroups)
        throw VulkanError(VK_ERROR_FEATURE_NOT_PRESENT, "a pipeline of full subgroups");
      info.stage.flags = VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT_EXT;
    }
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t id = 0; id < specialization.size(); ++id)
      entries.push_back({id, id * 4u, sizeof(uint32_t)});
    const VkSpecializationInfo constants{static_cast<uint32_t>(entries.size()), entries.data(),
                                         specialization.size_bytes(), specialization.data()};
    if (!specialization.empty()) info.stage.pSpecializationInfo = &constants;
    info.layout = layout_;
    if (context.pipeline_statistics_enabled())
      info.flags |= VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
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

std::vector<PipelineStatistic> ComputePipeline::statistics() const {
  if (!context_.pipeline_statistics_enabled()) return {};
  VkDevice device = context_.device();
  // Extension functions: the loader exports only the core ones.
  auto properties = reinterpret_cast<PFN_vkGetPipelineExecutablePropertiesKHR>(
      vkGetDeviceProcAddr(device, "vkGetPipelineExecutablePropertiesKHR"));
  auto statistics = reinterpret_cast<PFN_vkGetPipelineExecutableStatisticsKHR>(
      vkGetDeviceProcAddr(device, "vkGetPipelineExecutableStatisticsKHR"));
  VKI_REQUIRE(properties && statistics, Error,
              "the device enabled VK_KHR_pipeline_executable_properties without its functions");
  auto pipeline_info = make<VkPipelineInfoKHR>(VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR);
  pipeline_info.pipeline = pipeline_;
  uint32_t executables = 0;
  check(properties(device, &pipeline_info, &executables, nullptr),
        "vkGetPipelineExecutablePropertiesKHR");
  std::vector<PipelineStatistic> out;
  // A compute pipeline has one executable (its shader); the loop takes whatever the driver lists.
  for (uint32_t e = 0; e < executables; ++e) {
    auto executable =
        make<VkPipelineExecutableInfoKHR>(VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR);
    executable.pipeline = pipeline_;
    executable.executableIndex = e;
    uint32_t count = 0;
    check(statistics(device, &executable, &count, nullptr), "vkGetPipelineExecutableStatisticsKHR");
    std::vector<VkPipelineExecutableStatisticKHR> stats(
        count, make<VkPipelineExecutableStatisticKHR>(
                   VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR));
    check(statistics(device, &executable, &count, stats.data()),
          "vkGetPipelineExecutableStatisticsKHR");
    for (const auto& s : stats) {
      double value = 0;
      switch (s.format) {
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR:
          value = s.value.b32;
          break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR:
          value = double(s.value.i64);
          break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR:
          value = double(s.value.u64);
          break;
        case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR:
          value = s.value.f64;
          break;
        default:
          continue;
      }
      out.push_back({s.name, value});
    }
  }
  return out;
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
