// The CUDA combine backend as a sort-last compositor (composite::KeyCompositor): the rendered
// keys go into a key buffer CUDA shares (one device copy), the executor combines there with
// CudaKeyImage, and the composite is copied back for decode. Pipelines, by SortLastOptions:
//   GCC — backend = CombineBackend::Cpu, transport host-mpi;
//   GCG — compositor = cuda_compositor(context), transport host-mpi;
//   GGG — compositor = cuda_compositor(context) over a GPU transport (gpu_transports.hpp).
// All give bit-identical images (tests/gpu/test_cuda_combine.cpp checks the combine).
#pragma once

#include "composite/sort_last.hpp"

namespace vki::cuda {

// The compositor keeps a shared key buffer per rendered key buffer between frames (reallocated
// when the size changes), so virtual ranks may share it; `context` must outlive it.
composite::KeyCompositor cuda_compositor(vk::Context& context);

}  // namespace vki::cuda
