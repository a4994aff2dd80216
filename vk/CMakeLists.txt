add_library(vkinsitu_vk STATIC
  check.cpp
  device_info.cpp
  device_select.cpp
  context.cpp
  buffer.cpp
  timeline.cpp
  compute_pipeline.cpp
  graphics_pipeline.cpp
  timestamps.cpp)
target_link_libraries(vkinsitu_vk PUBLIC vkinsitu_util Vulkan::Vulkan)
