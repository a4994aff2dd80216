# Command-line contract tests: runs the vkinsitu binary on good and bad inputs (exit status,
# stderr message, no output left behind). Python 3 standard library only; `python3` is looked up
# on PATH when the test runs, so a build carried to another machine finds that machine's.
add_test(NAME cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:vkinsitu>)
set_tests_properties(cli PROPERTIES TIMEOUT 300 LABELS vulkan)
