# CUDA interop: the only folder that includes CUDA headers. Public headers here carry no CUDA
# types, so C++ code elsewhere (apps/, tests/) can use them without nvcc. Host code calling the
# CUDA runtime is plain C++20 (.cpp); only kernels are .cu, compiled by nvcc as C++17, so they
# include no project header that needs C++20.
add_library(vkinsitu_cuda STATIC
  cuda_devices.cu
  vulkan_device.cpp
  link_bandwidth.cpp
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

# GPU transports for GGG (gpu_transports.hpp) and the device messages they carry. NCCL is linked
# dynamically: DT_NEEDED is its soname, libnccl.so.2, found on the GPU machine at run time.
target_sources(vkinsitu_cuda PRIVATE
  message_kernels.cu
  device_messages.cpp
  cuda_ipc_transport.cpp
  rank_gpus.cpp
  gpu_transports.cpp
)
find_path(VKINSITU_NCCL_INCLUDE_DIR nccl.h HINTS ${CUDAToolkit_INCLUDE_DIRS})
find_library(VKINSITU_NCCL_LIBRARY NAMES nccl HINTS ${CUDAToolkit_LIBRARY_DIR})
if(VKINSITU_NCCL_INCLUDE_DIR AND VKINSITU_NCCL_LIBRARY)
  target_sources(vkinsitu_cuda PRIVATE nccl_transport.cpp)
  target_include_directories(vkinsitu_cuda PRIVATE ${VKINSITU_NCCL_INCLUDE_DIR})
  target_link_libraries(vkinsitu_cuda PRIVATE ${VKINSITU_NCCL_LIBRARY})
  set_property(SOURCE gpu_transports.cpp APPEND PROPERTY COMPILE_DEFINITIONS VKINSITU_GPU_NCCL=1)
else()
  message(STATUS "NCCL not found: --transport nccl is not built")
endif()
if(VKINSITU_MPI)
  target_sources(vkinsitu_cuda PRIVATE cuda_aware_mpi.cpp)
  target_link_libraries(vkinsitu_cuda PRIVATE MPI::MPI_C)
  set_property(SOURCE cuda_aware_mpi.cpp APPEND PROPERTY COMPILE_DEFINITIONS OMPI_SKIP_MPICXX=1
                                                                              MPICH_SKIP_MPICXX=1)
  set_property(SOURCE gpu_transports.cpp APPEND PROPERTY COMPILE_DEFINITIONS
                                                         VKINSITU_GPU_CUDA_AWARE_MPI=1)
endif()
