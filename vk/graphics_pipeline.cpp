#include "vk/graphics_pipeline.hpp"

#include <utility>

#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {
namespace {

VkShaderModule create_module(VkDevice device, std::span<const uint32_t> spirv) {
  auto info = make<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return module;
}

constexpr VkShaderStageFlags kStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

template <class F>
F device_function(const Context& context, const char* name) {
  auto f = reinterpret_cast<F>(vkGetDeviceProcAddr(context.device(), name));
  VKI_REQUIRE(f, Error, name << " is not available on " << context.info().name);
  return f;
}

}  // namespace

GraphicsPipeline::GraphicsPipeline(Context& context, const GraphicsPipelineDesc& desc)
    : context_(context), push_constant_bytes_(desc.push_constant_bytes) {
  VKI_REQUIRE(context.graphics_renderer_supported(), UsageError,
              context.info().name << " lacks what the graphics renderer needs (dynamic rendering, "
                                     "vertex and fragment stores and atomics); use the compute "
                                     "renderer");
  VkDevice device = context.device();
  VkShaderModule modules[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  try {
    modules[0] = create_module(device, desc.vertex_spirv);
    modules[1] = create_module(device, desc.fragment_spirv);

    VkPushConstantRange range{kStages, 0, desc.push_constant_bytes};
    auto layout_info =
        make<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    layout_info.pushConstantRangeCount = desc.push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_),
          "vkCreatePipelineLayout");

    VkPipelineShaderStageCreateInfo stages[2];
    const VkShaderStageFlagBits stage_bits[2] = {VK_SHADER_STAGE_VERTEX_BIT,
                                                 VK_SHADER_STAGE_FRAGMENT_BIT};
    for (int s = 0; s < 2; ++s) {
      stages[s] = make<VkPipelineShaderStageCreateInfo>(
          VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
      stages[s].stage = stage_bits[s];
      stages[s].module = modules[s];
      stages[s].pName = "main";
    }
    auto vertex_input = make<VkPipelineVertexInputStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO);
    auto assembly = make<VkPipelineInputAssemblyStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO);
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    auto viewport = make<VkPipelineViewportStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO);
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    auto raster = make<VkPipelineRasterizationStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO);
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;
    raster.lineWidth = 1.0f;
    auto multisample = make<VkPipelineMultisampleStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO);
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    auto depth = make<VkPipelineDepthStencilStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO);
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = VK_TRUE;
    depth.depthCompareOp = desc.depth_compare;
    auto blend = make<VkPipelineColorBlendStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO);
    const VkDynamicState dynamic_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    auto dynamic = make<VkPipelineDynamicStateCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO);
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;
    auto rendering = make<VkPipelineRenderingCreateInfoKHR>(
        VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO_KHR);
    rendering.depthAttachmentFormat = desc.depth_format;

    auto info = make<VkGraphicsPipelineCreateInfo>(VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                                   &rendering);
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = layout_;
    check(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_),
          "vkCreateGraphicsPipelines");
  } catch (...) {
    for (VkShaderModule m : modules)
      if (m) vkDestroyShaderModule(device, m, nullptr);
    release();
    throw;
  }
  for (VkShaderModule m : modules) vkDestroyShaderModule(device, m, nullptr);
}

GraphicsPipeline::~GraphicsPipeline() { release(); }

void GraphicsPipeline::release() {
  VkDevice device = context_.device();
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
}

void GraphicsPipeline::bind(VkCommandBuffer cb, const void* constants, uint32_t width,
                            uint32_t height) const {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  if (push_constant_bytes_)
    vkCmdPushConstants(cb, layout_, kStages, 0, push_constant_bytes_, constants);
  VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, {width, height}};
  vkCmdSetViewport(cb, 0, 1, &viewport);
  vkCmdSetScissor(cb, 0, 1, &scissor);
}

DepthAttachment::DepthAttachment(Context& context, uint32_t width, uint32_t height, VkFormat format)
    : context_(&context), width_(width), height_(height) {
  VkDevice device = context.device();
  try {
    begin_ = device_function<PFN_vkCmdBeginRenderingKHR>(context, "vkCmdBeginRenderingKHR");
    end_ = device_function<PFN_vkCmdEndRenderingKHR>(context, "vkCmdEndRenderingKHR");
    auto info = make<VkImageCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO);
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    check(vkCreateImage(device, &info, nullptr, &image_), "vkCreateImage");

    VkMemoryRequirements needs;
    vkGetImageMemoryRequirements(device, image_, &needs);
    const VkPhysicalDeviceMemoryProperties& memory = context.memory_properties();
    uint32_t type = memory.memoryTypeCount;
    for (uint32_t t = 0; t < memory.memoryTypeCount && type == memory.memoryTypeCount; ++t)
      if ((needs.memoryTypeBits & (1u << t)) &&
          (memory.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT))
        type = t;
    VKI_REQUIRE(type < memory.memoryTypeCount, Error,
                context.info().name << " has no device-local memory for a depth image");
    auto alloc = make<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
    alloc.allocationSize = needs.size;
    alloc.memoryTypeIndex = type;
    check(vkAllocateMemory(device, &alloc, nullptr, &memory_), "vkAllocateMemory");
    check(vkBindImageMemory(device, image_, memory_, 0), "vkBindImageMemory");

    auto view = make<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
    view.image = image_;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
    check(vkCreateImageView(device, &view, nullptr, &view_), "vkCreateImageView");
  } catch (...) {
    release();
    throw;
  }
}

DepthAttachment::~DepthAttachment() { release(); }

DepthAttachment::DepthAttachment(DepthAttachment&& other) noexcept { *this = std::move(other); }

DepthAttachment& DepthAttachment::operator=(DepthAttachment&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    image_ = std::exchange(other.image_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    begin_ = std::exchange(other.begin_, nullptr);
    end_ = std::exchange(other.end_, nullptr);
  }
  return *this;
}

void DepthAttachment::release() {
  if (!context_) return;
  VkDevice device = context_->device();
  if (view_) vkDestroyImageView(device, view_, nullptr);
  if (image_) vkDestroyImage(device, image_, nullptr);
  if (memory_) vkFreeMemory(device, memory_, nullptr);
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
}

void DepthAttachment::begin_rendering(VkCommandBuffer cb, float clear_depth) const {
  // The previous pass's depth writes finish before this one clears (old contents discarded).
  auto to_attachment = make<VkImageMemoryBarrier>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER);
  to_attachment.srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  to_attachment.dstAccessMask =
      VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  to_attachment.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  to_attachment.newLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  to_attachment.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_attachment.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_attachment.image = image_;
  to_attachment.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
  const VkPipelineStageFlags tests =
      VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  vkCmdPipelineBarrier(cb, tests, tests, 0, 0, nullptr, 0, nullptr, 1, &to_attachment);

  auto depth = make<VkRenderingAttachmentInfoKHR>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO_KHR);
  depth.imageView = view_;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {clear_depth, 0};
  auto info = make<VkRenderingInfoKHR>(VK_STRUCTURE_TYPE_RENDERING_INFO_KHR);
  info.renderArea = {{0, 0}, {width_, height_}};
  info.layerCount = 1;
  info.pDepthAttachment = &depth;
  begin_(cb, &info);
}

void DepthAttachment::end_rendering(VkCommandBuffer cb) const { end_(cb); }

}  // namespace vki::vk
