# bench_accuracy's quick run, checked for its rows and their errors (not its times).
add_test(NAME bench_accuracy_quick
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_accuracy.py
                 $<TARGET_FILE:bench_accuracy>)
set_tests_properties(bench_accuracy_quick PROPERTIES TIMEOUT 600 LABELS vulkan)
# bench/plot_frame_stages.py on the committed rows, and its refusals of bad input.
add_test(NAME plot_frame_stages
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_frame_stages.py ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_frame_stages PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# The benchmarks' --help and their refusals of bad flags (exit 2, the flag named).
set(_benches $<TARGET_FILE:bench_render> $<TARGET_FILE:bench_composite> $<TARGET_FILE:bench_readback>)
if(TARGET bench_accuracy)
  list(APPEND _benches $<TARGET_FILE:bench_accuracy>)
endif()
if(TARGET bench_dem_cuda)
  list(APPEND _benches $<TARGET_FILE:bench_dem_cuda>)
endif()
add_test(NAME bench_flags COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_flags.py ${_benches})
set_tests_properties(bench_flags PROPERTIES TIMEOUT 120)
