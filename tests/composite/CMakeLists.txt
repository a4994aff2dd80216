# Tests of composite/: schedules checked by a symbolic executor, with no messaging.
include(GoogleTest)
add_executable(test_schedules test_schedules.cpp schedule_simulator.cpp)
target_link_libraries(test_schedules PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_schedules)

add_executable(test_codecs test_codecs.cpp)
target_link_libraries(test_codecs PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_codecs)

add_executable(test_executor test_executor.cpp)
target_link_libraries(test_executor PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_executor)

add_executable(test_topology test_topology.cpp)
target_link_libraries(test_topology PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_topology)

add_executable(test_scene_summary test_scene_summary.cpp)
target_link_libraries(test_scene_summary PRIVATE vkinsitu_composite GTest::gtest_main)
gtest_discover_tests(test_scene_summary)

vkinsitu_vulkan_test(test_sort_last test_sort_last.cpp)
target_link_libraries(test_sort_last PRIVATE vkinsitu_sort_last)
