# GPU tests: interop and CUDA combine on the GPU CUDA uses, labelled "gpu" (one label only:
# gtest_discover_tests flattens a label list into separate property arguments), with the
# validation layer on. Without a CUDA device every such test reports
# SKIPPED, never passed. The UUID selection rules need no GPU and always build.
include(GoogleTest)

add_executable(test_vulkan_by_uuid test_vulkan_by_uuid.cpp)
target_link_libraries(test_vulkan_by_uuid PRIVATE vkinsitu_vk GTest::gtest_main)
gtest_discover_tests(test_vulkan_by_uuid)
# The executor's device-message seam of the GPU transports, on the host: needs no GPU.
add_executable(test_device_message_seam test_device_message_seam.cpp)
target_link_libraries(test_device_message_seam PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_device_message_seam)

if(VKINSITU_CUDA)
  function(vkinsitu_gpu_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE vkinsitu_cuda vkinsitu_test_support GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT VKINSITU_VALIDATION=1 LABELS gpu
                                    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300)
  endfunction()

  # cuda-ipc's one-node rule: host code only, so it runs without a GPU too.
  add_executable(test_cuda_ipc_nodes test_cuda_ipc_nodes.cpp)
  target_link_libraries(test_cuda_ipc_nodes PRIVATE vkinsitu_cuda GTest::gtest_main)
  target_include_directories(test_cuda_ipc_nodes PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(test_cuda_ipc_nodes)

  vkinsitu_gpu_test(test_cuda_interop test_cuda_interop.cpp simulation_kernels.cu)
  vkinsitu_gpu_test(test_cuda_combine test_cuda_combine.cpp)
  vkinsitu_gpu_test(test_cuda_pipelines test_cuda_pipelines.cpp)
  vkinsitu_gpu_test(test_device_messages test_device_messages.cpp)
  # The in situ API with VKI_MEMORY_CUDA (zero copy, copy-in), through the public C API.
  vkinsitu_gpu_test(test_insitu_cuda test_insitu_cuda.cpp simulation_kernels.cu)
  target_link_libraries(test_insitu_cuda PRIVATE vkinsitu_insitu)
  # `vkinsitu demo --backend cuda` writes non-blank frames; exit 77 (skipped) without a device.
  add_test(NAME demo_cuda_smoke
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_cuda.py $<TARGET_FILE:vkinsitu>)
  set_tests_properties(demo_cuda_smoke PROPERTIES LABELS gpu TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT VKINSITU_VALIDATION=1)

  # The pipelines under mpirun on the GPU: P = 1..8 ranks sharing it, every pipeline and GPU
  # transport byte-identical to one rank. Exit 77 (skipped) without a CUDA device.
  find_program(VKINSITU_GPU_MPIEXEC NAMES mpirun mpiexec)
  if(VKINSITU_MPI AND VKINSITU_GPU_MPIEXEC)
    # The CUDA DEM demo on 3 ranks sharing the GPU: the frames of one rank, byte for byte.
    add_test(NAME demo_cuda_mpi_np3
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_cuda.py $<TARGET_FILE:vkinsitu>
                     ${VKINSITU_GPU_MPIEXEC})
    set_tests_properties(demo_cuda_mpi_np3 PROPERTIES LABELS "gpu;mpi" TIMEOUT 600
                         SKIP_RETURN_CODE 77 ENVIRONMENT
                         "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    add_test(NAME gpu_mpi_pipelines
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_gpu_mpi_pipelines.py
                     $<TARGET_FILE:vkinsitu> ${VKINSITU_GPU_MPIEXEC})
    set_tests_properties(gpu_mpi_pipelines PROPERTIES LABELS "gpu;vulkan;mpi" TIMEOUT 900
                         SKIP_RETURN_CODE 77)
  endif()

  add_executable(bench_cuda_combine bench_cuda_combine.cpp)
  target_link_libraries(bench_cuda_combine PRIVATE vkinsitu_cuda)
  # Zero copy versus copy-in per frame through the C API (issue 5's measurement).
  add_executable(bench_zero_copy bench_zero_copy.cpp)
  target_link_libraries(bench_zero_copy PRIVATE vkinsitu_insitu vkinsitu_cuda vkinsitu_io)
  target_include_directories(bench_zero_copy PRIVATE ${PROJECT_SOURCE_DIR})
endif()

vkinsitu_own_mpi_session_dirs()
