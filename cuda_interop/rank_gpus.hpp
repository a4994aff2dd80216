// Which GPU each rank runs on, by UUID, agreed over a host transport: the GPU transports refuse
// (nccl) or adapt to (cuda-ipc) ranks that share one.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "composite/transport.hpp"

namespace vki::cuda {

// Collective over `control`: each rank's current CUDA device's UUID -> the ranks on it, the same
// on every rank. A rank whose CUDA runtime fails makes every rank throw CollectiveError.
std::map<std::string, std::vector<int>> ranks_by_gpu(composite::Transport& control);

}  // namespace vki::cuda
