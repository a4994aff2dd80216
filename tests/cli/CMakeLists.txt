# Command-line contract tests: runs the vkinsitu binary on good and bad inputs (exit status,
# stderr message, no output left behind). Python 3 standard library only; `python3` is looked up
# on PATH when the test runs, so a build carried to another machine finds that machine's.
# The harness is cli_harness.py; good runs and bad input are two tests, run in parallel.
add_test(NAME cli COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:vkinsitu>)
add_test(NAME cli_bad_input
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_bad_input.py $<TARGET_FILE:vkinsitu>)
set_tests_properties(cli cli_bad_input PROPERTIES TIMEOUT 300 LABELS vulkan)
