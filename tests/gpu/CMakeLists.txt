# GPU tests: interop and CUDA combine on the GPU CUDA uses, labelled "gpu" (one label only:
# gtest_discover_tests flattens a label list into separate property arguments), with the
# validation layer on. Without a CUDA device every such test reports
# SKIPPED, never passed. The UUID selection rules need no GPU and always build.
include(GoogleTest)

add_executable(test_vulkan_by_uuid test_vulkan_by_uuid.cpp)
target_link_libraries(test_vulkan_by_uuid PRIVATE vkinsitu_vk GTest::gtest_main)
gtest_discover_tests(test_vulkan_by_uuid)

if(VKINSITU_CUDA)
  function(vkinsitu_gpu_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE vkinsitu_cuda vkinsitu_test_support GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT VKINSITU_VALIDATION=1 LABELS gpu
                                    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)
  endfunction()

  vkinsitu_gpu_test(test_cuda_interop test_cuda_interop.cpp simulation_kernels.cu)
  vkinsitu_gpu_test(test_cuda_combine test_cuda_combine.cpp)
  vkinsitu_gpu_test(test_cuda_pipelines test_cuda_pipelines.cpp)

  add_executable(bench_cuda_combine bench_cuda_combine.cpp)
  target_link_libraries(bench_cuda_combine PRIVATE vkinsitu_cuda)
endif()
