// Kernels the device messages of the GPU transports need beyond combine_kernels.hpp, behind
// plain launchers (no CUDA types, C++17) like those. Pointers are device pointers.
#pragma once

#include <cstdint>

#include "cuda_interop/combine_kernels.hpp"

namespace vki::cuda::kernels {

// Sets *covered to 1 if any of `count` keys is not background (the caller zeroes it first): a
// region that is all background travels as an empty message.
void any_covered(const uint64_t* keys, uint64_t count, uint32_t* covered, Stream stream);

}  // namespace vki::cuda::kernels
