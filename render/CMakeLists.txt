add_library(vkinsitu_render STATIC
  camera.cpp
  style.cpp
  compute_rasterizer.cpp
  compute_rasterizer_record.cpp
  compute_rasterizer_upload.cpp
  raster_options.cpp
  graphics_sphere_pass.cpp)
target_link_libraries(vkinsitu_render PUBLIC vkinsitu_vk vkinsitu_io vkinsitu_shaders vkinsitu_util)
