# Sort-last `vkinsitu render` under an MPI launcher: byte-identical to one rank for every rank
# count (1..8), strategy, codec, partition and combine backend; compact within its documented
# error; --gather none tiles; per-rank inputs; faults (a rank's bad input, ranks that disagree,
# bad flags) end every rank with a clear message and no output, never a hang. Python 3 standard
# library only; skipped (not added) where no MPI launcher is installed.
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
if(MPIEXEC_EXECUTABLE)
  foreach(name render faults)
    add_test(NAME mpi_${name}
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_${name}.py
                     $<TARGET_FILE:vkinsitu> ${MPIEXEC_EXECUTABLE})
    set_tests_properties(mpi_${name} PROPERTIES TIMEOUT 600 LABELS "vulkan;mpi"
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endif()

vkinsitu_own_mpi_session_dirs()
