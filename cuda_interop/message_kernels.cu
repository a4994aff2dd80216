#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

#include "cuda_interop/message_kernels.hpp"

namespace vki::cuda::kernels {
namespace {

constexpr int kThreads = 256;

__global__ void any_covered_kernel(const uint64_t* keys, uint64_t count, uint32_t* covered) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    if (keys[i] != ~uint64_t{0}) {
      *covered = 1;  // every writer stores the same value: no atomic needed
      return;
    }
  }
}

}  // namespace

void any_covered(const uint64_t* keys, uint64_t count, uint32_t* covered, Stream stream) {
  if (count == 0) return;
  const uint64_t wanted = (count + kThreads - 1) / kThreads;
  const unsigned blocks = static_cast<unsigned>(wanted < 4096 ? wanted : 4096);
  any_covered_kernel<<<blocks, kThreads, 0, stream>>>(keys, count, covered);
  cudaError_t result = cudaGetLastError();
  if (result != cudaSuccess)
    throw std::runtime_error(std::string("launch of any_covered: ") + cudaGetErrorString(result));
}

}  // namespace vki::cuda::kernels
