# CUDA interop: the only folder that includes CUDA headers. Public headers here carry no CUDA
# types, so C++ code elsewhere (apps/, tests/) can use them without nvcc. Host code calling the
# CUDA runtime is plain C++20 (.cpp); only kernels are .cu, compiled by nvcc as C++17, so they
# include no project header that needs C++20.
add_library(vkinsitu_cuda STATIC
  cuda_devices.cu
  vulkan_device.cpp
  external_memory.cpp
  external_timeline.cpp
  queue_ownership.cpp
  frame_handoff.cpp
  shared_particles.cpp
  shared_keys.cpp
  combine_kernels.cu
  cuda_key_image.cpp
  cuda_compositor.cpp
)
target_link_libraries(vkinsitu_cuda PUBLIC vkinsitu_util vkinsitu_vk vkinsitu_render vkinsitu_sort_last
                                           CUDA::cudart_static)
target_compile_definitions(vkinsitu_cuda PUBLIC VKINSITU_HAVE_CUDA=1)
