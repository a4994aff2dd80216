#include "dem/cuda/slab_exchange.hpp"

#include <algorithm>

#include "dem/halo.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

constexpr std::size_t kGhost = ParticleState::kGhostRecord;

template <typename T>
void copy_to_device(DeviceArray<T>& device, const std::vector<T>& host, cudaStream_t stream) {
  if (host.empty()) return;
  if (device.size() < host.size()) {
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // kernels may still read the old array
    device = DeviceArray<T>(host.size() + host.size() / 2);
  }
  VKI_CUDA_CHECK(cudaMemcpyAsync(device.data(), host.data(), host.size() * sizeof(T),
                                 cudaMemcpyHostToDevice, stream));
}

template <typename T>
void copy_to_host(std::vector<T>& host, const DeviceArray<T>& device, std::size_t count,
                  cudaStream_t stream) {
  if (count > 0) device.download(host, count, stream);
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));
  host.resize(count);
}

}  // namespace

std::size_t SlabExchange::bytes() const {
  return flag_.bytes() + selected_.bytes() + selected_count_.bytes() + moves_.bytes() +
         scratch_.bytes() + records_.bytes();
}

ParticleState SlabExchange::download_edge(const DeviceState& particles, std::size_t owned,
                                          cudaStream_t stream) {
  const auto count = static_cast<uint32_t>(owned);
  if (flag_.size() < owned) {
    flag_ = DeviceArray<uint8_t>(particles.capacity());
    selected_ = DeviceArray<uint32_t>(particles.capacity());
    scratch_ = DeviceArray<unsigned char>(
        kernels::select_scratch_bytes(static_cast<uint32_t>(particles.capacity())));
  }
  if (selected_count_.size() == 0) selected_count_ = DeviceArray<uint32_t>(1);
  kernels::select_edge(scratch_.data(), scratch_.bytes(), count, particles.x.data(), slab_.lo,
                       slab_.hi, width_, flag_.data(), selected_.data(), selected_count_.data(),
                       stream);
  std::vector<uint32_t> selected_count;
  copy_to_host(selected_count, selected_count_, 1, stream);
  const std::size_t edge = selected_count[0];
  if (records_.size() < edge * kGhost) records_ = DeviceArray<double>(edge * kGhost * 3 / 2);
  kernels::pack_ghosts(static_cast<uint32_t>(edge), selected_.data(), particles.arrays(),
                       records_.data(), stream);
  edge_index_.clear();
  host_records_.clear();
  if (edge > 0) {  // both downloads behind one wait
    selected_.download(edge_index_, edge, stream);
    records_.download(host_records_, edge * kGhost, stream);
  }
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream));

  // Every edge particle as owned, without history: only the leaving ones need theirs.
  ParticleState state;
  for (std::size_t k = 0; k < edge; ++k) state.unpack_ghost(&host_records_[k * kGhost]);
  state.local_count = edge;
  state.contact_partner.assign(edge * kMaxContacts, kNoPartner);
  for (auto* spring : {&state.spring_x, &state.spring_y, &state.spring_z})
    spring->assign(edge * kMaxContacts, 0.0);
  return state;
}

void SlabExchange::close_holes(const DeviceState& particles, const std::vector<uint32_t>& leaving,
                               std::size_t owned, cudaStream_t stream) {
  const std::size_t remaining = owned - leaving.size();
  std::vector<uint32_t> moves;
  auto next_leaving = std::lower_bound(leaving.begin(), leaving.end(), remaining);
  auto hole = leaving.begin();
  for (std::size_t from = remaining; from < owned && hole != leaving.end() && *hole < remaining;
       ++from) {
    if (next_leaving != leaving.end() && *next_leaving == from) {
      ++next_leaving;  // a migrant itself: nothing to keep
      continue;
    }
    moves.insert(moves.end(), {*hole++, static_cast<uint32_t>(from)});
  }
  copy_to_device(moves_, moves, stream);
  kernels::move_particles(static_cast<uint32_t>(moves.size() / 2), moves_.data(),
                          particles.mutable_particles(), stream);
}

void SlabExchange::upload(const DeviceState& particles, const std::vector<double>& records,
                          bool with_history, std::size_t first, cudaStream_t stream) {
  const std::size_t record = with_history ? ParticleState::kMigrantRecord : kGhost;
  copy_to_device(records_, records, stream);
  kernels::unpack_particles(static_cast<uint32_t>(records.size() / record), records_.data(),
                            with_history, static_cast<uint32_t>(first),
                            particles.mutable_particles(), stream);
}

std::size_t SlabExchange::run(DeviceState& particles, std::size_t& owned, std::size_t& ghosts,
                              Domain& domain, cudaStream_t stream) {
  ghosts = 0;
  ParticleState edge = download_edge(particles, owned, stream);
  // The leaving particles (migrate()'s test) bring their spring history along.
  std::vector<uint32_t> leaving_edge, leaving;
  for (std::size_t k = 0; k < edge.local_count; ++k) {
    if (edge.x[k] < slab_.lo || edge.x[k] >= slab_.hi) {
      leaving_edge.push_back(static_cast<uint32_t>(k));
      leaving.push_back(edge_index_[k]);
    }
  }
  if (!leaving.empty()) {
    copy_to_device(moves_, leaving, stream);
    const std::size_t values = leaving.size() * kernels::kHistoryRecord;
    if (records_.size() < values) records_ = DeviceArray<double>(values + values / 2);
    kernels::pack_histories(static_cast<uint32_t>(leaving.size()), moves_.data(),
                            particles.arrays(), records_.data(), stream);
    copy_to_host(host_records_, records_, values, stream);
    for (std::size_t m = 0; m < leaving.size(); ++m) {
      const double* history = &host_records_[m * kernels::kHistoryRecord];
      for (int s = 0; s < kMaxContacts; ++s) {
        const std::size_t slot = leaving_edge[m] * kMaxContacts + s;
        edge.contact_partner[slot] = static_cast<uint32_t>(history[4 * s]);
        edge.spring_x[slot] = history[4 * s + 1];
        edge.spring_y[slot] = history[4 * s + 2];
        edge.spring_z[slot] = history[4 * s + 3];
      }
    }
  }

  const std::size_t kept = edge.local_count - leaving.size();
  const std::size_t left = migrate(edge, slab_, domain);
  VKI_REQUIRE(left == leaving.size(), Error,
              "dem: the CUDA slab exchange found " << leaving.size()
                                                   << " particles leaving, migrate() " << left);
  exchange_halo(edge, slab_, width_, domain);

  const std::size_t remaining = owned - left, arrived = edge.local_count - kept;
  const std::size_t ghost_count = edge.total_count() - edge.local_count;
  particles.reserve(remaining + arrived + ghost_count, owned, stream);
  close_holes(particles, leaving, owned, stream);
  std::vector<double> records;
  for (std::size_t i = kept; i < edge.local_count; ++i) edge.pack_migrant(i, records);
  upload(particles, records, true, remaining, stream);
  records.clear();
  for (std::size_t i = edge.local_count; i < edge.total_count(); ++i) edge.pack_ghost(i, records);
  upload(particles, records, false, remaining + arrived, stream);
  owned = remaining + arrived;
  ghosts = ghost_count;
  return left;
}

}  // namespace vki::dem
