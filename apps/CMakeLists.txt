add_executable(vkinsitu main.cpp info_command.cpp render_command.cpp render_output.cpp)
target_link_libraries(vkinsitu PRIVATE vkinsitu_render nlohmann_json::nlohmann_json CLI11::CLI11)
# `vkinsitu demo`: the DEM stepped here, visualized through the public API (libvkinsitu_api).
target_sources(vkinsitu PRIVATE demo_command.cpp demo_options.cpp demo_progress.cpp
                                demo_ranks.cpp demo_report.cpp demo_video.cpp demo_visualizer.cpp)
target_link_libraries(vkinsitu PRIVATE vkinsitu_dem vkinsitu::vkinsitu)
if(VKINSITU_CUDA)
  target_link_libraries(vkinsitu PRIVATE vkinsitu_cuda)
  target_sources(vkinsitu PRIVATE demo_cuda.cpp)  # `demo --backend cuda`
  target_link_libraries(vkinsitu PRIVATE vkinsitu_dem_cuda)
endif()
if(VKINSITU_MPI)
  target_sources(vkinsitu PRIVATE render_sort_last.cpp demo_ranks_mpi.cpp)
  target_link_libraries(vkinsitu PRIVATE vkinsitu_mpi vkinsitu_sort_last vkinsitu_dem_mpi)
endif()
