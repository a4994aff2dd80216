// The `cuda-aware-mpi` transport: the host-mpi transport given device pointers, which only an MPI
// library built with CUDA support accepts (others crash or read garbage). Support is asked of the
// library at run time (Open MPI: MPIX_Query_cuda_support), since the binary may meet another MPI
// build than the one it was compiled against; without it the transport is refused on every rank.
#pragma once

#include <memory>
#include <string>

#include "composite/transport.hpp"

namespace vki::cuda {

// Empty when the running MPI library takes device pointers, else why not.
std::string mpi_cuda_unsupported_reason();

// Collective over `control` (which must be host-mpi and outlive the result).
std::unique_ptr<composite::Transport> open_cuda_aware_mpi_transport(composite::Transport& control);

}  // namespace vki::cuda
