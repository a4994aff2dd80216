// A compute pipeline built from embedded SPIR-V. Shaders read every buffer through device
// addresses, so the only interface is a push-constant block of `push_constant_bytes`; there are
// no descriptor sets to manage.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vki::vk {

class Context;

// One of the driver's statistics of a pipeline's code, as the driver names it ("Register
// Count" on NVIDIA); booleans are 0 or 1.
struct PipelineStatistic {
  std::string name;
  double value;
};

class ComputePipeline {
 public:
  // `specialization`: values of the shader's 32-bit specialization constants 0, 1, ...
  // `full_subgroups`: every subgroup launched with all its invocations active, which a shader
  // that lays out shared memory by gl_SubgroupID * gl_SubgroupSize needs; only where
  // full_subgroups_of(the device, the workgroup's width) (VulkanError otherwise).
  ComputePipeline(Context& context, std::span<const uint32_t> spirv, uint32_t push_constant_bytes,
                  std::span<const uint32_t> specialization = {}, bool full_subgroups = false);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  // Binds the pipeline, pushes `constants` and dispatches `groups` workgroups.
  void dispatch(VkCommandBuffer cb, const void* constants, uint32_t groups_x, uint32_t groups_y = 1,
                uint32_t groups_z = 1) const;
  uint32_t push_constant_bytes() const { return push_constant_bytes_; }
  // The embedded SPIR-V it was built from (for Context::pipeline's other specializations).
  std::span<const uint32_t> spirv() const { return spirv_; }
  // The specialization constants it was built with, for variants of them.
  const std::vector<uint32_t>& specialization() const { return specialization_; }
  // The driver's statistics of its code where the context captures them
  // (Context::pipeline_statistics_enabled); otherwise none.
  std::vector<PipelineStatistic> statistics() const;

 private:
  void release();

  Context& context_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  uint32_t push_constant_bytes_;
  std::span<const uint32_t> spirv_;
  std::vector<uint32_t> specialization_;
};

// Splits `groups` workgroups into an (x, y) grid within the device's per-dimension limit; the
// shader recovers the flat index as gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x.
struct Grid {
  uint32_t x, y;
};
Grid grid_for(uint64_t groups, uint32_t max_per_dimension);

}  // namespace vki::vk
