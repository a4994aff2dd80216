# The example simulations (c_example.c, cpp_example.cpp). Built in the vkinsitu tree, or on
# their own against an installed vkinsitu, as a simulation would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
# tests/insitu runs both, in the tree and out of it.
if(NOT TARGET vkinsitu::vkinsitu)
  cmake_minimum_required(VERSION 3.16)
  project(vkinsitu_examples LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  find_package(vkinsitu REQUIRED)
  if(vkinsitu_WITH_MPI)
    find_package(MPI COMPONENTS C)
  endif()
  set(VKINSITU_MPI ${MPI_C_FOUND})
endif()

add_executable(c_example c_example.c)
target_link_libraries(c_example PRIVATE vkinsitu::vkinsitu)
if(NOT WIN32)
  target_link_libraries(c_example PRIVATE m)
endif()
if(VKINSITU_MPI)
  target_compile_definitions(c_example PRIVATE VKINSITU_EXAMPLE_MPI=1 OMPI_SKIP_MPICXX=1)
  target_link_libraries(c_example PRIVATE MPI::MPI_C)
endif()

add_executable(cpp_example cpp_example.cpp)
target_link_libraries(cpp_example PRIVATE vkinsitu::vkinsitu)
