# Test suites. Every test that touches Vulkan runs with the Khronos validation layer on and fails
# on any validation message; VKINSITU_DEVICE picks the device (lavapipe here, gpu on a GPU host).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(vkinsitu_test_support STATIC
  support/test_context.cpp
  support/image_compare.cpp
  reference/ray_caster.cpp)
target_link_libraries(vkinsitu_test_support PUBLIC vkinsitu_render GTest::gtest)
target_include_directories(vkinsitu_test_support PUBLIC ${PROJECT_SOURCE_DIR})

set(VKINSITU_TEST_ENV "VKINSITU_VALIDATION=1;VKINSITU_TEST_OUTPUT=${CMAKE_BINARY_DIR}/test_output")

add_executable(test_device_select vk/test_device_select.cpp)
target_link_libraries(test_device_select PRIVATE vkinsitu_vk GTest::gtest_main)
gtest_discover_tests(test_device_select)

add_executable(test_camera render/test_camera.cpp)
target_link_libraries(test_camera PRIVATE vkinsitu_render GTest::gtest_main)
gtest_discover_tests(test_camera)

foreach(suite vk_core compute_rasterizer)
  if(suite STREQUAL vk_core)
    set(_src vk/test_vk_core.cpp)
  else()
    set(_src render/test_compute_rasterizer.cpp)
  endif()
  add_executable(test_${suite} ${_src})
  target_link_libraries(test_${suite} PRIVATE vkinsitu_test_support GTest::gtest_main)
  gtest_discover_tests(test_${suite} PROPERTIES ENVIRONMENT "${VKINSITU_TEST_ENV}" LABELS vulkan
                       DISCOVERY_TIMEOUT 60)
endforeach()

add_subdirectory(io)
add_subdirectory(cli)
