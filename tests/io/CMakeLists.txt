# Tests of io/: readers, generators, writers.
include(GoogleTest)
add_executable(test_io
  test_csv.cpp
  test_float32_precision.cpp
  test_generators.cpp
  test_lammps.cpp
  test_npy.cpp
  test_particle_source.cpp
  test_png_and_atomic.cpp
  test_spatial_order.cpp
)
target_link_libraries(test_io PRIVATE vkinsitu_io GTest::gtest_main)
gtest_discover_tests(test_io)
