# Compositing: schedules (one strategy per file under schedules/), codecs and the CPU combine.
# One source per line, so additions from different changes merge cleanly.
add_library(vkinsitu_composite STATIC
  schedule.cpp
  schedules/direct_send.cpp
  schedules/binary_tree.cpp
  schedules/binary_swap.cpp
  schedules/radix_k.cpp
  codec.cpp
  cpu_combine.cpp
  transport.cpp
  local_transport.cpp
  key_image.cpp
  composite_buffers.cpp
  executor.cpp
  partition.cpp
  placed_transport.cpp
  topology.cpp
  scene_summary.cpp
)
target_link_libraries(vkinsitu_composite PUBLIC vkinsitu_util)
# partition.cpp uses the particle bounds of render/camera.
target_link_libraries(vkinsitu_composite PUBLIC vkinsitu_render)
# cpu_combine.cpp splits large combines over std::thread.
target_link_libraries(vkinsitu_composite PRIVATE Threads::Threads)

# Sort-last frames on Vulkan: the Vulkan combine backend and render -> composite -> decode.
add_library(vkinsitu_sort_last STATIC
  vulkan_key_image.cpp
  sort_last.cpp
)
target_link_libraries(vkinsitu_sort_last PUBLIC vkinsitu_composite vkinsitu_render)

# The host-mpi transport; the only MPI code.
if(VKINSITU_MPI)
  add_library(vkinsitu_mpi STATIC mpi_transport.cpp)
  target_link_libraries(vkinsitu_mpi PUBLIC vkinsitu_composite PRIVATE MPI::MPI_C)
  target_compile_definitions(vkinsitu_mpi PUBLIC VKINSITU_HAVE_MPI=1 PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
