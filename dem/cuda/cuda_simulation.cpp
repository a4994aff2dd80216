#include "dem/cuda/cuda_simulation.hpp"

#include <cuda_runtime.h>

#include <bit>
#include <climits>
#include <numeric>

#include "cuda_interop/cuda_check.hpp"
#include "dem/cell_list.hpp"
#include "dem/cuda/dem_kernels.hpp"
#include "dem/cuda/device_array.hpp"
#include "dem/cuda/device_state.hpp"
#include "dem/cuda/slab_exchange.hpp"
#include "dem/simulation.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

// The CPU simulation validates the configuration and particles, builds the initial state and
// the step parameters; the CUDA backend starts from exactly that.
struct HostStart {
  ParticleState state;
  StepParameters parameters;
  CellView cells;  // geometry only: the device fills start and entries
  Slab slab;
};

HostStart host_start(const DemConfig& config, Domain& domain,
                     const std::vector<InitialParticle>& particles) {
  const Simulation host(config, domain, 1, particles);
  const double cell = host.parameters().cell_size;
  const CellList cells(config.box, cell, host.slab().lo - cell, host.slab().hi + cell);
  return {host.state(), host.step_parameters(), cells.view(), host.slab()};
}

}  // namespace

std::string cuda_device_name() {
  int count = 0;
  const cudaError_t result = cudaGetDeviceCount(&count);
  VKI_REQUIRE(result == cudaSuccess && count > 0, Error,
              "dem: the CUDA backend found no CUDA device (cudaGetDeviceCount: "
                  << (result == cudaSuccess ? "0 devices" : cudaGetErrorString(result)) << ")");
  int device = 0;
  VKI_CUDA_CHECK(cudaGetDevice(&device));
  cudaDeviceProp properties;
  VKI_CUDA_CHECK(cudaGetDeviceProperties(&properties, device));
  return properties.name;
}

namespace {

// The step stream and the events that order it with a renderer's stream; first in Device, so the
// device is checked for before any allocation and the stream outlives the arrays.
struct StepStream {
  StepStream() {
    cuda_device_name();  // a clear error when there is no device
    VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    VKI_CUDA_CHECK(cudaEventCreateWithFlags(&stepped, cudaEventDisableTiming));
    VKI_CUDA_CHECK(cudaEventCreateWithFlags(&rendered, cudaEventDisableTiming));
  }
  ~StepStream() {
    cudaStreamSynchronize(stream);  // nothing to report from a destructor
    cudaEventDestroy(rendered);
    cudaEventDestroy(stepped);
    cudaStreamDestroy(stream);
  }
  StepStream(const StepStream&) = delete;
  StepStream& operator=(const StepStream&) = delete;

  cudaStream_t stream = nullptr;
  cudaEvent_t stepped = nullptr, rendered = nullptr;
};

}  // namespace

struct CudaSimulation::Device {
  // On several ranks the arrays start with room for half as many particles again (migration
  // and ghosts), so that reallocation is rare.
  Device(const HostStart& start, std::size_t id_count, int ranks, double halo_width)
      : parameters(start.parameters),
        cells(start.cells),
        particles(start.state,
                  ranks == 1 ? start.state.local_count : start.state.local_count * 3 / 2,
                  streams.stream),
        exchange(start.slab, halo_width) {
    const std::size_t cell_count = static_cast<std::size_t>(cells.n[0]) * cells.n[1] * cells.n[2];
    VKI_REQUIRE(cell_count <= INT_MAX, UsageError,
                "dem: the box holds " << cell_count << " cells, more than the cell index range ("
                                      << INT_MAX << "); use a smaller box or larger particles");
    cell_total = static_cast<uint32_t>(cell_count);
    // Keys are cell << id_bits | id. On one rank index order is id order (nothing reorders the
    // particles), so a stable sort on the cell bits alone lists each cell by id; on several,
    // migration reorders them and the sort takes the id bits too.
    id_bits = std::max(1, static_cast<int>(std::bit_width(id_count)));
    begin_bit = ranks == 1 ? id_bits : 0;
    end_bit = id_bits + std::max(1, static_cast<int>(std::bit_width(cell_total - 1u)));
    start_of_cell = DeviceArray<uint32_t>(cell_count + 1);
    cells.start = start_of_cell.data();
    fit_cell_list();
  }

  ~Device() { cudaStreamSynchronize(streams.stream); }  // before the arrays go

  // The cell list's arrays follow the particles' capacity.
  void fit_cell_list() {
    const std::size_t capacity = particles.capacity();
    if (order.size() >= capacity && order.size() > 0) return;
    const std::size_t room = std::max<std::size_t>(capacity, 1);
    key = DeviceArray<uint64_t>(room);
    sorted_key = DeviceArray<uint64_t>(room);
    entries = DeviceArray<uint32_t>(room);
    order = DeviceArray<uint32_t>(room);
    std::vector<uint32_t> ascending(room);
    std::iota(ascending.begin(), ascending.end(), 0u);
    order.upload(ascending, stream);
    scratch = DeviceArray<unsigned char>(
        kernels::sort_scratch_bytes(static_cast<uint32_t>(room), begin_bit, end_bit));
    cells.entries = entries.data();
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // the host vector may go now
  }

  std::size_t bytes() const {
    return particles.bytes() + exchange.bytes() + scratch.bytes() + key.bytes() +
           sorted_key.bytes() + entries.bytes() + order.bytes() + start_of_cell.bytes();
  }

  StepStream streams;
  const cudaStream_t stream = streams.stream;
  StepParameters parameters;
  CellView cells;
  uint32_t cell_total = 0;
  int id_bits = 1, begin_bit = 1, end_bit = 2;
  DeviceState particles;
  SlabExchange exchange;
  DeviceArray<uint64_t> key, sorted_key;
  DeviceArray<uint32_t> entries, order, start_of_cell;
  DeviceArray<unsigned char> scratch;
};

CudaSimulation::CudaSimulation(const DemConfig& config, Domain& domain)
    : CudaSimulation(config, domain, jittered_lattice(config)) {}

CudaSimulation::CudaSimulation(const DemConfig& config, Domain& domain,
                               const std::vector<InitialParticle>& particles)
    : config_(config), derived_(derive(config)), domain_(domain) {
  const HostStart start = host_start(config, domain, particles);
  count_ = start.state.local_count;
  device_ = std::make_unique<Device>(start, particles.size(), domain.size(), derived_.cell_size);
}

CudaSimulation::~CudaSimulation() = default;

CUstream_st* CudaSimulation::stream() const { return device_->stream; }

void CudaSimulation::synchronize() const { VKI_CUDA_CHECK(cudaStreamSynchronize(device_->stream)); }

std::size_t CudaSimulation::device_bytes() const { return device_->bytes(); }

void CudaSimulation::step() {
  Device& d = *device_;
  if (domain_.size() > 1) {
    synchronize();  // the exchange waits for the last step anyway; its time starts after
    const Clock::time_point exchange_start = Clock::now();
    migrated_ += d.exchange.run(d.particles, count_, ghosts_, domain_, d.stream);
    d.fit_cell_list();
    exchange_ms_ += ms_since(exchange_start);
  }
  const auto owned = static_cast<uint32_t>(count_);
  const auto total = static_cast<uint32_t>(count_ + ghosts_);
  const ParticleArrays a = d.particles.arrays();
  kernels::compute_cell_keys(total, a.x, a.y, a.z, a.id, d.cells, d.id_bits, d.key.data(),
                             d.stream);
  kernels::sort_by_cell(d.scratch.data(), d.scratch.bytes(), d.key.data(), d.sorted_key.data(),
                        d.order.data(), d.entries.data(), total, d.begin_bit, d.end_bit, d.stream);
  kernels::find_cell_starts(d.sorted_key.data(), d.id_bits, total, d.cell_total,
                            d.start_of_cell.data(), d.stream);
  StepParameters p = d.parameters;
  p.time = time_;
  kernels::compute_forces(owned, p, a, d.cells, d.stream);
  kernels::integrate(owned, config_.density, derived_.dt, a, d.stream);
  ++steps_;
  time_ = steps_ * derived_.dt;  // as the CPU counts time, so the gas jets agree
}

void CudaSimulation::advance(uint64_t steps) {
  for (uint64_t s = 0; s < steps; ++s) step();
}

void CudaSimulation::write_render_particles(float* xyzr, float* speed,
                                            const std::array<double, 3>& origin,
                                            CUstream_st* stream) {
  VKI_REQUIRE(xyzr != nullptr, UsageError, "dem: write_render_particles needs a position buffer");
  VKI_REQUIRE(reinterpret_cast<std::uintptr_t>(xyzr) % 16 == 0, UsageError,
              "dem: write_render_particles: the position buffer "
                  << static_cast<const void*>(xyzr)
                  << " is not 16-byte aligned (it holds float4 records)");
  Device& d = *device_;
  // The render stream waits for the last step; the next step waits for the export.
  VKI_CUDA_CHECK(cudaEventRecord(d.streams.stepped, d.stream));
  VKI_CUDA_CHECK(cudaStreamWaitEvent(stream, d.streams.stepped, 0));
  kernels::write_render_particles(static_cast<uint32_t>(count_), d.particles.arrays(),
                                  origin.data(), xyzr, speed, stream);
  VKI_CUDA_CHECK(cudaEventRecord(d.streams.rendered, stream));
  VKI_CUDA_CHECK(cudaStreamWaitEvent(d.stream, d.streams.rendered, 0));
}

uint64_t CudaSimulation::global_count() { return domain_.sum(uint64_t{count_}); }

std::size_t CudaSimulation::cell_entries_out_of_id_order() const {
  const Device& d = *device_;
  const std::size_t total = count_ + ghosts_;
  std::vector<uint32_t> start, entries, id;
  d.start_of_cell.download(start, d.stream);
  d.entries.download(entries, total, d.stream);
  d.particles.id.download(id, total, d.stream);
  synchronize();
  std::size_t out_of_order = 0;
  for (std::size_t c = 0; c + 1 < start.size(); ++c) {
    for (uint32_t e = start[c] + 1; e < start[c + 1]; ++e)
      out_of_order += id[entries[e - 1]] > id[entries[e]];
  }
  return out_of_order;
}

ParticleState CudaSimulation::download() const {
  const Device& d = *device_;
  return d.particles.download(count_ + ghosts_, count_, d.stream);
}

}  // namespace vki::dem
