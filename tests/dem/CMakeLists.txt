# Tests of dem/: the contact law against closed forms, configuration errors, whole-simulation
# physics on one rank, and (with MPI) decomposition invariants under mpirun.
include(GoogleTest)
foreach(name test_dem_contact test_dem_config test_dem_simulation)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vkinsitu_dem GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS dem)
endforeach()
target_link_libraries(test_dem_simulation PRIVATE vkinsitu_dem_particles)

# Under mpirun: migration on 1-4 ranks, and 3 ranks against 1. Named dem_mpi* so the sanitizer
# pass can leave them out (OpenMPI's own allocations trip LeakSanitizer).
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
if(VKINSITU_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(test_dem_mpi test_dem_mpi.cpp)
  target_link_libraries(test_dem_mpi PRIVATE vkinsitu_dem_mpi GTest::gtest)
  set(_dem_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  foreach(ranks 1 2 3 4)
    add_test(NAME dem_mpi_migration_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${ranks} $<TARGET_FILE:test_dem_mpi>
                     --gtest_filter=DemMpi.MigrationConservesParticlesWhileSettling)
    set_tests_properties(dem_mpi_migration_np${ranks} PROPERTIES
                         TIMEOUT 120 LABELS "dem;mpi" ENVIRONMENT "${_dem_mpi_env}")
  endforeach()
  add_test(NAME dem_mpi_ranks_match_np3
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 3 $<TARGET_FILE:test_dem_mpi>
                   --gtest_filter=DemMpi.ThreeRanksMatchOneRankExactly)
  set_tests_properties(dem_mpi_ranks_match_np3 PROPERTIES
                       TIMEOUT 120 LABELS "dem;mpi" ENVIRONMENT "${_dem_mpi_env}"
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()

# The CUDA backend on 3 ranks of one GPU against 1 rank: SKIPPED without a device.
if(VKINSITU_CUDA AND VKINSITU_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(test_dem_mpi_cuda test_dem_mpi_cuda.cpp)
  target_link_libraries(test_dem_mpi_cuda PRIVATE vkinsitu_dem_cuda vkinsitu_dem_mpi GTest::gtest)
  add_test(NAME dem_mpi_cuda_np3
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 3 $<TARGET_FILE:test_dem_mpi_cuda>)
  set_tests_properties(dem_mpi_cuda_np3 PROPERTIES
                       TIMEOUT 300 LABELS "dem;mpi;gpu" ENVIRONMENT "${_dem_mpi_env}"
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()

# The CUDA backend against the CPU one, on the GPU CUDA uses: SKIPPED without a device.
if(VKINSITU_CUDA)
  add_executable(test_dem_cuda test_dem_cuda.cpp)
  target_link_libraries(test_dem_cuda PRIVATE vkinsitu_dem_cuda GTest::gtest_main)
  gtest_discover_tests(test_dem_cuda PROPERTIES LABELS gpu TIMEOUT 300
                                                SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()

vkinsitu_own_mpi_session_dirs()
