#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

#include "tests/gpu/simulation_kernels.hpp"

namespace vki::test {
namespace {

__host__ __device__ Float4 sphere_at(uint64_t index, uint64_t step, uint64_t side) {
  const float x = static_cast<float>(index % side) - 0.5f * static_cast<float>(side);
  const float y = static_cast<float>(index / side % side) - 0.5f * static_cast<float>(side);
  const float z = -0.01f * static_cast<float>(step % 1000);
  return {x, y, z, 0.3f};
}

__global__ void write_step_kernel(Float4* positions, uint64_t count, uint64_t step, uint64_t side) {
  const uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x;
  if (i >= count) return;
  // Write a wrong value first, then the right one after some busy work: a render that does not
  // wait for the "written" signal sees the wrong value.
  positions[i] = {1e30f, 1e30f, 1e30f, 0.3f};
  __threadfence();
  const long long until = clock64() + 20000;
  while (clock64() < until) {
  }
  positions[i] = sphere_at(i, step, side);
}

}  // namespace

Float4 expected_sphere(uint64_t index, uint64_t step, uint64_t side) {
  return sphere_at(index, step, side);
}

void write_step(Float4* positions, uint64_t count, uint64_t step, uint64_t side,
                CUstream_st* stream) {
  const unsigned blocks = static_cast<unsigned>((count + 255) / 256);
  write_step_kernel<<<blocks, 256, 0, stream>>>(positions, count, step, side);
  cudaError_t result = cudaGetLastError();
  if (result != cudaSuccess)
    throw std::runtime_error(std::string("write_step launch: ") + cudaGetErrorString(result));
}

}  // namespace vki::test
