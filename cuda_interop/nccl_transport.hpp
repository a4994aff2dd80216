// The `nccl` transport: ncclSend/ncclRecv, grouped per round. NCCL matches messages by order and
// needs equal counts on both sides, so each message's size travels first over `control`; the
// first wait_any of a round waits for all sizes and runs the round's transfers as one NCCL group
// (ranks post every send and receive of a round before waiting: executor.hpp).
// One rank per GPU: ranks that share a device would hang in ncclCommInitRank, so their UUIDs are
// compared first and sharing is refused on every rank.
#pragma once

#include <memory>

#include "composite/transport.hpp"

namespace vki::cuda {

// Collective over `control`, which must outlive the result.
std::unique_ptr<composite::Transport> open_nccl_transport(composite::Transport& control);

}  // namespace vki::cuda
