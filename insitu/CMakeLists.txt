# The in situ API behind include/vkinsitu/: a shared library (libvkinsitu_api) whose only
# exported symbols are the C functions of vkinsitu.h / vkinsitu_mpi.h. The internal static
# libraries are linked into it whole-hidden (-fPIC, --exclude-libs), so an installed simulation
# links one library and needs none of Vulkan's, libpng's or the C++ internals' headers.
set(_internal vkinsitu_util vkinsitu_io vkinsitu_vk vkinsitu_shaders vkinsitu_render
              vkinsitu_composite vkinsitu_sort_last)
if(VKINSITU_MPI)
  list(APPEND _internal vkinsitu_mpi)
endif()
if(VKINSITU_CUDA)
  list(APPEND _internal vkinsitu_cuda)
endif()
set_target_properties(${_internal} PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(vkinsitu_insitu SHARED
  api_error.cpp
  config.cpp
  config_file.cpp
  output_pattern.cpp
  particle_input.cpp
  session.cpp
  registry.cpp
  c_api.cpp
)
if(VKINSITU_MPI)
  target_sources(vkinsitu_insitu PRIVATE c_api_mpi.cpp)
  target_link_libraries(vkinsitu_insitu PRIVATE vkinsitu_mpi MPI::MPI_C)
  target_compile_definitions(vkinsitu_insitu PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
# VKI_MEMORY_CUDA (zero copy and copy-in, cuda_particles.hpp); vkinsitu_cuda defines
# VKINSITU_HAVE_CUDA, which session.cpp and particle_input.cpp test.
if(VKINSITU_CUDA)
  target_sources(vkinsitu_insitu PRIVATE cuda_particles.cpp cuda_particle_kernels.cu)
  target_link_libraries(vkinsitu_insitu PRIVATE vkinsitu_cuda)
endif()
target_link_libraries(vkinsitu_insitu PRIVATE vkinsitu_sort_last nlohmann_json::nlohmann_json)
target_include_directories(vkinsitu_insitu
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(vkinsitu_insitu PROPERTIES
  OUTPUT_NAME vkinsitu_api
  EXPORT_NAME vkinsitu
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  CUDA_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(vkinsitu_insitu PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
add_library(vkinsitu::vkinsitu ALIAS vkinsitu_insitu)

# Installation: library, public headers, CMake package (vkinsitu::vkinsitu) and pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS vkinsitu_insitu EXPORT vkinsituTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(_public vkinsitu.h vkinsitu.hpp)
if(VKINSITU_MPI)
  list(APPEND _public vkinsitu_mpi.h vkinsitu_mpi.hpp)
endif()
list(TRANSFORM _public PREPEND ${PROJECT_SOURCE_DIR}/include/vkinsitu/)
install(FILES ${_public} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkinsitu)
set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/vkinsitu)
install(EXPORT vkinsituTargets NAMESPACE vkinsitu:: DESTINATION ${_cmake_dir})
set(VKINSITU_WITH_MPI ${VKINSITU_MPI})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vkinsituConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vkinsituConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkinsituConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkinsituConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vkinsituConfigVersion.cmake
        DESTINATION ${_cmake_dir})
file(RELATIVE_PATH VKINSITU_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${PROJECT_SOURCE_DIR}/cmake/vkinsitu.pc.in ${CMAKE_CURRENT_BINARY_DIR}/vkinsitu.pc
               @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkinsitu.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
