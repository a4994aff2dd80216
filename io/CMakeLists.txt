# Particle readers and generators, and the image and array writers.
add_library(vkinsitu_io STATIC
  atomic_file.cpp
  csv_reader.cpp
  float32_precision.cpp
  generators.cpp
  lammps_reader.cpp
  npy.cpp
  particle_rows.cpp
  particle_source.cpp
  png_encoder.cpp
  png_writer.cpp
  reserve_particles.cpp
  spatial_order.cpp
  sphere_extent.cpp
  text_fields.cpp
)
target_link_libraries(vkinsitu_io PUBLIC vkinsitu_util PRIVATE PNG::PNG ZLIB::ZLIB)
