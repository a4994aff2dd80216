# `vkinsitu demo` end to end on lavapipe (tests/demo/test_demo.py, Python 3 standard library):
# frames written, decodable, not blank, the bed moving; --async renders the same frames; bad
# flags exit 2 and write nothing; demo.mp4 where ffmpeg is (else skipped); under mpirun the
# frames equal one rank's. demo_mpi_np3 drives mpirun, so the sanitizer pass leaves it out
# (OpenMPI's own allocations).
set(_demo_test ${CMAKE_CURRENT_SOURCE_DIR}/test_demo.py)
add_test(NAME demo_single COMMAND python3 ${_demo_test} $<TARGET_FILE:vkinsitu> single)
add_test(NAME demo_flags COMMAND python3 ${_demo_test} $<TARGET_FILE:vkinsitu> flags)
add_test(NAME demo_video COMMAND python3 ${_demo_test} $<TARGET_FILE:vkinsitu> video)
set_tests_properties(demo_single demo_flags demo_video PROPERTIES TIMEOUT 300 LABELS "vulkan;demo")
set_tests_properties(demo_video PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
if(VKINSITU_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME demo_mpi_np3
           COMMAND python3 ${_demo_test} $<TARGET_FILE:vkinsitu> mpi ${MPIEXEC_EXECUTABLE} 3)
  set_tests_properties(demo_mpi_np3 PROPERTIES TIMEOUT 300 LABELS "vulkan;mpi;demo"
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()

# The closing report's verdicts, from apps/demo_report.cpp alone.
add_executable(test_demo_report test_demo_report.cpp ${PROJECT_SOURCE_DIR}/apps/demo_report.cpp)
target_link_libraries(test_demo_report PRIVATE vkinsitu_dem vkinsitu_io vkinsitu::vkinsitu
                                               nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_demo_report PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_demo_report)

vkinsitu_own_mpi_session_dirs()
