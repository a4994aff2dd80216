#include <cub/device/device_radix_sort.cuh>

#include "cuda_interop/cuda_check.hpp"
#include "dem/cuda/dem_kernels.hpp"

namespace vki::dem::kernels {
namespace {

// Register-heavy (a particle's whole contact history lives in the thread): small blocks.
constexpr int kForceBlock = 128;
constexpr int kBlock = 256;

unsigned blocks_for(uint32_t count, int block) { return (count + block - 1) / block; }

__device__ uint32_t thread_index() { return blockIdx.x * blockDim.x + threadIdx.x; }

void check_launch() { VKI_CUDA_CHECK(cudaGetLastError()); }

__global__ void cells_kernel(uint32_t count, const double* x, const double* y, const double* z,
                             const uint32_t* id, CellView cells, int id_bits, uint64_t* key) {
  const uint32_t i = thread_index();
  if (i >= count) return;
  const auto cell = static_cast<uint64_t>(cell_of_position(cells, x[i], y[i], z[i]));
  key[i] = cell << id_bits | id[i];
}

// Binary search: the first sorted entry whose cell is not below c.
__global__ void starts_kernel(const uint64_t* sorted_key, int id_bits, uint32_t count,
                              uint32_t cell_count, uint32_t* start) {
  const uint32_t c = thread_index();
  if (c > cell_count) return;
  uint32_t lo = 0, hi = count;
  while (lo < hi) {
    const uint32_t mid = lo + (hi - lo) / 2;
    if (sorted_key[mid] >> id_bits < c) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  start[c] = lo;
}

__global__ void forces_kernel(uint32_t count, StepParameters p, ParticleArrays a, CellView cells) {
  const uint32_t i = thread_index();
  if (i < count) particle_force(i, p, a, cells);
}

__global__ void integrate_kernel(uint32_t count, double density, double dt, ParticleArrays a) {
  const uint32_t i = thread_index();
  if (i < count) integrate_particle(i, density, dt, a);
}

__global__ void render_kernel(uint32_t count, ParticleArrays a, double ox, double oy, double oz,
                              float4* xyzr, float* speed) {
  const uint32_t i = thread_index();
  if (i >= count) return;
  xyzr[i] = make_float4(static_cast<float>(a.x[i] - ox), static_cast<float>(a.y[i] - oy),
                        static_cast<float>(a.z[i] - oz), static_cast<float>(a.radius[i]));
  if (speed != nullptr) {
    speed[i] = static_cast<float>(sqrt(a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]));
  }
}

}  // namespace

void compute_cell_keys(uint32_t count, const double* x, const double* y, const double* z,
                       const uint32_t* id, const CellView& cells, int id_bits, uint64_t* key,
                       cudaStream_t stream) {
  if (count == 0) return;
  cells_kernel<<<blocks_for(count, kBlock), kBlock, 0, stream>>>(count, x, y, z, id, cells, id_bits,
                                                                 key);
  check_launch();
}

std::size_t sort_scratch_bytes(uint32_t count, int begin_bit, int end_bit) {
  std::size_t bytes = 0;
  VKI_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(
      nullptr, bytes, static_cast<const uint64_t*>(nullptr), static_cast<uint64_t*>(nullptr),
      static_cast<const uint32_t*>(nullptr), static_cast<uint32_t*>(nullptr), count, begin_bit,
      end_bit));
  return bytes;
}

void sort_by_cell(void* scratch, std::size_t scratch_bytes, const uint64_t* key,
                  uint64_t* sorted_key, const uint32_t* order, uint32_t* entries, uint32_t count,
                  int begin_bit, int end_bit, cudaStream_t stream) {
  VKI_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(scratch, scratch_bytes, key, sorted_key, order,
                                                 entries, count, begin_bit, end_bit, stream));
}

void find_cell_starts(const uint64_t* sorted_key, int id_bits, uint32_t count, uint32_t cell_count,
                      uint32_t* start, cudaStream_t stream) {
  starts_kernel<<<blocks_for(cell_count + 1, kBlock), kBlock, 0, stream>>>(
      sorted_key, id_bits, count, cell_count, start);
  check_launch();
}

void compute_forces(uint32_t count, const StepParameters& p, const ParticleArrays& a,
                    const CellView& cells, cudaStream_t stream) {
  if (count == 0) return;
  forces_kernel<<<blocks_for(count, kForceBlock), kForceBlock, 0, stream>>>(count, p, a, cells);
  check_launch();
}

void integrate(uint32_t count, double density, double dt, const ParticleArrays& a,
               cudaStream_t stream) {
  if (count == 0) return;
  integrate_kernel<<<blocks_for(count, kBlock), kBlock, 0, stream>>>(count, density, dt, a);
  check_launch();
}

void write_render_particles(uint32_t count, const ParticleArrays& a, const double origin[3],
                            float* xyzr, float* speed, cudaStream_t stream) {
  if (count == 0) return;
  render_kernel<<<blocks_for(count, kBlock), kBlock, 0, stream>>>(
      count, a, origin[0], origin[1], origin[2], reinterpret_cast<float4*>(xyzr), speed);
  check_launch();
}

}  // namespace vki::dem::kernels
