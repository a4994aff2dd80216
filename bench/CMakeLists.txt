add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE vkinsitu_render nlohmann_json::nlohmann_json CLI11::CLI11)
add_executable(bench_composite bench_composite.cpp)
target_link_libraries(bench_composite PRIVATE vkinsitu_sort_last nlohmann_json::nlohmann_json
                                              CLI11::CLI11)
if(VKINSITU_CUDA)  # --combines cuda
  target_link_libraries(bench_composite PRIVATE vkinsitu_cuda)
endif()
# Measures the renderers against the tests' exact reference ray caster, so it needs the tests.
if(VKINSITU_TESTS)
  add_executable(bench_accuracy bench_accuracy.cpp)
  target_link_libraries(bench_accuracy PRIVATE vkinsitu_test_support nlohmann_json::nlohmann_json
                                               CLI11::CLI11)
endif()
add_executable(bench_readback bench_readback.cpp)
target_link_libraries(bench_readback PRIVATE vkinsitu_vk nlohmann_json::nlohmann_json CLI11::CLI11)
