# Test suites. Every test that touches Vulkan runs with the Khronos validation layer on and fails
# on any validation message; VKINSITU_DEVICE picks the device (lavapipe here, gpu on a GPU host).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(vkinsitu_test_support STATIC
  support/test_context.cpp
  support/image_compare.cpp
  reference/ray_caster.cpp
  reference/binned_ray_caster.cpp)
target_link_libraries(vkinsitu_test_support PUBLIC vkinsitu_render GTest::gtest)
target_include_directories(vkinsitu_test_support PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(test_device_select vk/test_device_select.cpp)
target_link_libraries(test_device_select PRIVATE vkinsitu_vk GTest::gtest_main)
gtest_discover_tests(test_device_select)

add_executable(test_camera render/test_camera.cpp)
target_link_libraries(test_camera PRIVATE vkinsitu_render GTest::gtest_main)
gtest_discover_tests(test_camera)

# A test that runs on the Vulkan device: labelled "vulkan", validation layer on. Failure images go
# to test_output/ in the working directory (build/tests).
function(vkinsitu_vulkan_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vkinsitu_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT VKINSITU_VALIDATION=1 LABELS vulkan
                                  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

vkinsitu_vulkan_test(test_vk_core vk/test_vk_core.cpp)
vkinsitu_vulkan_test(test_compute_rasterizer render/test_compute_rasterizer.cpp)
vkinsitu_vulkan_test(test_pass1_variants render/test_pass1_variants.cpp)
vkinsitu_vulkan_test(test_extremes render/test_extremes.cpp)
vkinsitu_vulkan_test(test_graphics_renderer render/test_graphics_renderer.cpp)
vkinsitu_vulkan_test(test_quality render/test_quality.cpp)
vkinsitu_vulkan_test(test_binned_reference render/test_binned_reference.cpp)
vkinsitu_vulkan_test(test_frame_timings render/test_frame_timings.cpp)

# OpenMPI 4 jobs that CTest starts side by side share one session directory in /tmp, and one
# job's cleanup can remove it while another creates its own below it ("orte_session_dir failed",
# open-mpi/ompi#8510; seen once here, mpi_render beside mpi_faults). Called at the end of each
# folder that adds mpirun tests: its tests labelled mpi get session directories of their own
# (in /tmp, whose short path leaves room for the sockets OpenMPI puts there).
function(vkinsitu_own_mpi_session_dirs)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} LABELS labels)
    if(labels AND "mpi" IN_LIST labels)
      set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT
                   "OMPI_MCA_orte_tmpdir_base=/tmp/vkinsitu-mpi-${test}")
    endif()
  endforeach()
endfunction()

add_subdirectory(bench)
add_subdirectory(io)
add_subdirectory(composite)
add_subdirectory(cli)
add_subdirectory(dem)
add_subdirectory(demo)
add_subdirectory(insitu)
add_subdirectory(gpu)
if(VKINSITU_MPI)
  add_subdirectory(mpi)
endif()
