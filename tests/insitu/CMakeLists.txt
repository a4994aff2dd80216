# Tests of the in situ API: the C API contract (bad calls, config files, bit-identical images),
# the examples in the tree and under mpirun, and the installed package used out of tree.
vkinsitu_vulkan_test(test_c_api test_c_api.cpp)
target_link_libraries(test_c_api PRIVATE vkinsitu_insitu)
vkinsitu_vulkan_test(test_background_write test_background_write.cpp)
target_link_libraries(test_background_write PRIVATE vkinsitu_insitu)
# The array reader alone, built from its sources: the library exports only the C API.
add_executable(test_particle_input test_particle_input.cpp
               ${PROJECT_SOURCE_DIR}/insitu/particle_input.cpp)
target_include_directories(test_particle_input PRIVATE ${PROJECT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(test_particle_input PRIVATE vkinsitu_io GTest::gtest_main)
gtest_discover_tests(test_particle_input)

set(_env VKINSITU_VALIDATION=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
if(VKINSITU_SANITIZE)
  # The examples initialize MPI, whose own allocations LeakSanitizer reports; memory errors are
  # still caught.
  list(APPEND _env ASAN_OPTIONS=detect_leaks=0)
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR}/example_output)
add_test(NAME insitu_c_example COMMAND ${CMAKE_COMMAND} -E env ${_env}
         sh -c "mkdir -p ${_out}/c && $<TARGET_FILE:c_example> ${_out}/c")
add_test(NAME insitu_cpp_example COMMAND ${CMAKE_COMMAND} -E env ${_env}
         sh -c "mkdir -p ${_out}/cpp && $<TARGET_FILE:cpp_example> ${_out}/cpp")
set_tests_properties(insitu_c_example insitu_cpp_example PROPERTIES LABELS vulkan TIMEOUT 120)

find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
if(VKINSITU_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME insitu_mpi_c_example COMMAND ${CMAKE_COMMAND} -E env ${_env}
           sh -c "mkdir -p ${_out}/mpi && ${MPIEXEC_EXECUTABLE} -np 3 --oversubscribe \
$<TARGET_FILE:c_example> ${_out}/mpi")
  set_tests_properties(insitu_mpi_c_example PROPERTIES LABELS "vulkan;mpi" TIMEOUT 180)

  # One bad rank in a collective call: every rank returns, the others with VKI_ERROR_COLLECTIVE.
  add_executable(mpi_collective_errors mpi_collective_errors.c)
  target_link_libraries(mpi_collective_errors PRIVATE vkinsitu_insitu MPI::MPI_C)
  add_test(NAME insitu_mpi_collective_errors COMMAND ${CMAKE_COMMAND} -E env ${_env}
           sh -c "mkdir -p ${_out}/collective && ${MPIEXEC_EXECUTABLE} -np 3 --oversubscribe \
$<TARGET_FILE:mpi_collective_errors> ${_out}/collective")
  set_tests_properties(insitu_mpi_collective_errors PROPERTIES LABELS "vulkan;mpi" TIMEOUT 120)
endif()

# Install into a prefix inside the build tree, then build examples/ against it with CMake
# (find_package) and c_example.c with pkg-config, and run both.
add_test(NAME insitu_install_out_of_tree
         COMMAND ${CMAKE_COMMAND} -E env ${_env}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/install_out_of_tree.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/out_of_tree)
set_tests_properties(insitu_install_out_of_tree PROPERTIES LABELS vulkan TIMEOUT 600)

vkinsitu_own_mpi_session_dirs()
