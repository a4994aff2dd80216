# bench_accuracy's quick run, checked for its rows and their errors (not its times).
add_test(NAME bench_accuracy_quick
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_accuracy.py
                 $<TARGET_FILE:bench_accuracy>)
set_tests_properties(bench_accuracy_quick PROPERTIES TIMEOUT 600 LABELS vulkan)
# bench/plot_frame_stages.py on the committed rows, and its refusals of bad input.
add_test(NAME plot_frame_stages
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_frame_stages.py ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_frame_stages PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
