# Command-line contract tests: runs the vkinsitu binary on good and bad inputs (exit status,
# stderr message, no output left behind). Python 3 standard library only.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:vkinsitu>)
set_tests_properties(cli PROPERTIES TIMEOUT 300 LABELS vulkan)
