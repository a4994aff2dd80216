# The demo DEM simulation: the core (CPU backend, slab decomposition behind dem::Domain) builds
# without MPI; MpiDomain and the renderer adapter are separate libraries. One source per line.
add_library(vkinsitu_dem STATIC
  cell_list.cpp
  config.cpp
  cpu_backend.cpp
  domain.cpp
  halo.cpp
  initial_condition.cpp
  particle_state.cpp
  simulation.cpp
)
target_link_libraries(vkinsitu_dem PUBLIC vkinsitu_util PRIVATE Threads::Threads)

# This rank's particles as io's Particles, for the renderer.
add_library(vkinsitu_dem_particles STATIC to_particles.cpp)
target_link_libraries(vkinsitu_dem_particles PUBLIC vkinsitu_dem vkinsitu_io)

# dem::MpiDomain; its header includes mpi.h, so MPI is a public dependency.
if(VKINSITU_MPI)
  add_library(vkinsitu_dem_mpi STATIC mpi_domain.cpp)
  target_link_libraries(vkinsitu_dem_mpi PUBLIC vkinsitu_dem MPI::MPI_C)
  target_compile_definitions(vkinsitu_dem_mpi PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

# The CUDA backend: kernels (.cu, nvcc, C++17) run the shared per-particle functions; host code is
# C++20. No FMA contraction in the kernels, so each operation rounds as it does on the CPU.
if(VKINSITU_CUDA)
  add_library(vkinsitu_dem_cuda STATIC
    cuda/cuda_simulation.cpp
    cuda/dem_kernels.cu
    cuda/device_state.cpp
    cuda/exchange_kernels.cu
    cuda/slab_exchange.cpp
  )
  target_link_libraries(vkinsitu_dem_cuda PUBLIC vkinsitu_dem CUDA::cudart_static)
  target_compile_options(vkinsitu_dem_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)

  add_executable(bench_dem_cuda cuda/bench_dem_cuda.cpp)
  target_link_libraries(bench_dem_cuda PRIVATE vkinsitu_dem_cuda nlohmann_json::nlohmann_json
                                               CLI11::CLI11)
endif()
