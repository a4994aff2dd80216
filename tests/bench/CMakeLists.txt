# bench_accuracy's quick run, checked for its rows and their errors (not its times).
add_test(NAME bench_accuracy_quick
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_accuracy.py
                 $<TARGET_FILE:bench_accuracy>)
set_tests_properties(bench_accuracy_quick PROPERTIES TIMEOUT 600 LABELS vulkan)
