// The GPU transports of GGG (DESIGN.md, "Transports are interchangeable"): messages are device
// memory of the CUDA combine (Transport::memory() == Device), and each transport runs its small
// control messages (sizes, handles, bootstrap) over a host transport, `control` (host-mpi):
//   cuda-ipc        — ranks on one node, also sharing one GPU: each receiver sends a CUDA IPC
//                     handle of its receive buffer, the sender copies into it device to device
//                     and reports the size (cuda_ipc_transport.hpp);
//   nccl            — ncclSend/ncclRecv grouped per round, sizes first over `control`; one rank
//                     per GPU, refused for ranks that share one (nccl_transport.hpp);
//   cuda-aware-mpi  — device pointers straight to MPI, refused where the MPI library is not
//                     CUDA-aware (cuda_aware_mpi.hpp).
// This header has no CUDA types.
#pragma once

#include <memory>
#include <string>

#include "composite/transport.hpp"

namespace vki::cuda {

// "cuda-ipc | nccl | cuda-aware-mpi".
const char* gpu_transport_names();
bool is_gpu_transport(const std::string& name);

// Collective over `control`, which must outlive the result: opens transport `name` on the current
// CUDA device of every rank, or every rank throws composite::CollectiveError saying why.
std::unique_ptr<composite::Transport> open_gpu_transport(const std::string& name,
                                                         composite::Transport& control);

}  // namespace vki::cuda
