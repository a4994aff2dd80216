// Migration and halo exchange for the CUDA backend on several ranks, with the CPU's own code:
// the device picks the owned particles near a slab face (a few percent of a thick slab) and
// packs them as migrant records; the host turns them into a ParticleState and runs migrate() and
// exchange_halo() of dem/halo.hpp on it, so the messages and the choice of what to send are the
// CPU backend's, bit for bit; the device then fills the migrants' holes with particles from the
// end of the owned range and appends the arrivals and the ghosts. Only the edge crosses PCIe.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/cuda/device_array.hpp"
#include "dem/cuda/device_state.hpp"
#include "dem/domain.hpp"

namespace vki::dem {

class SlabExchange {
 public:
  // width: the halo depth, one cell.
  SlabExchange(const Slab& slab, double width) : slab_(slab), width_(width) {}

  // Drops the ghosts of [0, owned + ghosts), migrates, appends the neighbours' ghosts; updates
  // owned and ghosts and returns how many particles left this rank. Collective; waits for the
  // stream twice (the edge's size, then its records).
  std::size_t run(DeviceState& particles, std::size_t& owned, std::size_t& ghosts, Domain& domain,
                  cudaStream_t stream);

  std::size_t bytes() const;  // of the device scratch

 private:
  // The selected edge particles' records, downloaded as a host state of their own.
  ParticleState download_edge(const DeviceState& particles, std::size_t owned, cudaStream_t stream);
  // Moves the owned particles from the end of [0, owned) into the migrants' slots.
  void close_holes(const DeviceState& particles, const std::vector<uint32_t>& leaving,
                   std::size_t owned, cudaStream_t stream);
  void upload(const DeviceState& particles, const std::vector<double>& records, bool with_history,
              std::size_t first, cudaStream_t stream);

  Slab slab_;
  double width_;
  DeviceArray<uint8_t> flag_;
  DeviceArray<uint32_t> selected_, selected_count_, moves_;
  DeviceArray<unsigned char> scratch_;
  DeviceArray<double> records_;
  std::vector<uint32_t> edge_index_;  // device index of each edge particle, ascending
  std::vector<double> host_records_;
};

}  // namespace vki::dem
