// The `cuda-ipc` transport: processes on one node, on one GPU or several, exchange messages by
// device copies. The receiver exports its receive buffer (cudaIpcGetMemHandle) and sends the
// handle over `control`; the sender opens it, copies its message in (cudaMemcpyAsync, peer to
// peer across GPUs), closes it and sends the byte count back. The receiver frees or reuses its
// buffer only after that reply, when no peer holds it open any more.
#pragma once

#include <memory>
#include <string>

#include "composite/transport.hpp"

namespace vki::cuda {

// Not collective; `control` must outlive the result. `one_gpu`: every rank runs on the same GPU,
// where a message's copy costs far less than its handshake (Transport::latency_bound).
std::unique_ptr<composite::Transport> make_cuda_ipc_transport(composite::Transport& control,
                                                              bool one_gpu);

// Collective over `control`: empty when every rank runs on one host, otherwise which hosts they
// run on (CUDA IPC reaches the GPUs of one node only). The same answer on every rank.
std::string ranks_on_several_nodes(composite::Transport& control);

}  // namespace vki::cuda
