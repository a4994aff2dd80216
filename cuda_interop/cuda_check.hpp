// CUDA runtime errors as vki::Error, naming the call that failed. Only CUDA code (cuda_interop/,
// dem/cuda/) includes this (it pulls in cuda_runtime.h); checks are always on, release builds
// included.
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "util/error.hpp"

namespace vki::cuda {

inline void check(cudaError_t result, const char* what) {
  if (result == cudaSuccess) return;
  throw Error(std::string(what) + ": " + cudaGetErrorName(result) + " (" +
              cudaGetErrorString(result) + ")");
}

}  // namespace vki::cuda

#define VKI_CUDA_CHECK(call) ::vki::cuda::check((call), #call)
