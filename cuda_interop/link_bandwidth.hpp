// The link-bandwidth matrix the topology-aware placement needs (composite/topology.hpp), measured
// between the CUDA devices of the ranks: every rank times a copy from its device to each other
// rank's device (peer access enabled where cudaDeviceCanAccessPeer allows, staged otherwise), and
// the ranks gather the rows. Ranks on the same device get one shared value (no link is crossed),
// and measured values are rounded to two significant digits so that timing noise between equal
// links does not reorder the ranks.
#pragma once

#include "composite/topology.hpp"
#include "composite/transport.hpp"

namespace vki::cuda {

// Collective over `control`; `device` is this rank's CUDA device (bind_local_rank_device()).
composite::LinkBandwidth measure_link_bandwidth(composite::Transport& control, int device);

}  // namespace vki::cuda
