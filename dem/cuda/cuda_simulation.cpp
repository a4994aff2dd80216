#include "dem/cuda/cuda_simulation.hpp"

#include <cuda_runtime.h>

#include <bit>
#include <climits>
#include <numeric>

#include "cuda_interop/cuda_check.hpp"
#include "dem/cell_list.hpp"
#include "dem/cuda/dem_kernels.hpp"
#include "dem/cuda/device_array.hpp"
#include "dem/simulation.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

const DemConfig& single_rank(const DemConfig& config, const Domain& domain) {
  VKI_REQUIRE(domain.size() == 1, UsageError,
              "dem: the CUDA backend runs on one rank, but the domain has "
                  << domain.size() << " ranks; run one rank per simulation or use the CPU backend");
  return config;
}

// The CPU simulation validates the configuration and particles, builds the initial state and
// the step parameters; the CUDA backend starts from exactly that.
struct HostStart {
  ParticleState state;
  StepParameters parameters;
  CellView cells;  // geometry only: the device fills start and entries
};

HostStart host_start(const DemConfig& config, Domain& domain,
                     const std::vector<InitialParticle>& particles) {
  const Simulation host(config, domain, 1, particles);
  const double cell = host.parameters().cell_size;
  const CellList cells(config.box, cell, host.slab().lo - cell, host.slab().hi + cell);
  return {host.state(), host.step_parameters(), cells.view()};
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

struct CudaSimulation::Device {
  Device(const HostStart& start, std::size_t count)
      : parameters(start.parameters), cells(start.cells) {
    cuda_device_name();  // a clear error when there is no device
    VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    VKI_CUDA_CHECK(cudaEventCreateWithFlags(&stepped, cudaEventDisableTiming));
    VKI_CUDA_CHECK(cudaEventCreateWithFlags(&rendered, cudaEventDisableTiming));
    const ParticleState& s = start.state;
    for (auto [device, host] : {std::pair{&x, &s.x},
                                {&y, &s.y},
                                {&z, &s.z},
                                {&vx, &s.vx},
                                {&vy, &s.vy},
                                {&vz, &s.vz},
                                {&wx, &s.wx},
                                {&wy, &s.wy},
                                {&wz, &s.wz},
                                {&radius, &s.radius},
                                {&spring_x, &s.spring_x},
                                {&spring_y, &s.spring_y},
                                {&spring_z, &s.spring_z}}) {
      *device = DeviceArray<double>(host->size());
      device->upload(*host, stream);
    }
    for (auto* force : {&fx, &fy, &fz, &tx, &ty, &tz}) {
      *force = DeviceArray<double>(count);
      VKI_CUDA_CHECK(cudaMemsetAsync(force->data(), 0, force->bytes(), stream));
    }
    id = DeviceArray<uint32_t>(count);
    id.upload(s.id, stream);
    partner = DeviceArray<uint32_t>(s.contact_partner.size());
    partner.upload(s.contact_partner, stream);

    const std::size_t cell_count = static_cast<std::size_t>(cells.n[0]) * cells.n[1] * cells.n[2];
    VKI_REQUIRE(cell_count <= INT_MAX, UsageError,
                "dem: the box holds " << cell_count << " cells, more than the cell index range ("
                                      << INT_MAX << "); use a smaller box or larger particles");
    cell_total = static_cast<uint32_t>(cell_count);
    key_bits = std::max(1, static_cast<int>(std::bit_width(cell_total - 1u)));
    cell_of = DeviceArray<uint32_t>(count);
    sorted_cell = DeviceArray<uint32_t>(count);
    entries = DeviceArray<uint32_t>(count);
    order = DeviceArray<uint32_t>(count);
    std::vector<uint32_t> ascending(count);
    std::iota(ascending.begin(), ascending.end(), 0u);
    order.upload(ascending, stream);
    start_of_cell = DeviceArray<uint32_t>(cell_count + 1);
    scratch = DeviceArray<unsigned char>(
        kernels::sort_scratch_bytes(static_cast<uint32_t>(count), key_bits));
    cells.start = start_of_cell.data();
    cells.entries = entries.data();
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // the host vectors may go now
  }

  ~Device() {
    cudaStreamSynchronize(stream);  // nothing to report from a destructor
    cudaEventDestroy(rendered);
    cudaEventDestroy(stepped);
    cudaStreamDestroy(stream);
  }

  ParticleArrays arrays() const {
    return {x.data(),       y.data(),  z.data(),       vx.data(),       vy.data(),
            vz.data(),      wx.data(), wy.data(),      wz.data(),       radius.data(),
            id.data(),      fx.data(), fy.data(),      fz.data(),       tx.data(),
            ty.data(),      tz.data(), partner.data(), spring_x.data(), spring_y.data(),
            spring_z.data()};
  }

  std::size_t bytes() const {
    std::size_t total = scratch.bytes() + id.bytes() + partner.bytes() + cell_of.bytes() +
                        sorted_cell.bytes() + entries.bytes() + order.bytes() +
                        start_of_cell.bytes();
    for (const auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius, &fx, &fy, &fz, &tx,
                          &ty, &tz, &spring_x, &spring_y, &spring_z})
      total += a->bytes();
    return total;
  }

  StepParameters parameters;
  CellView cells;
  uint32_t cell_total = 0;
  int key_bits = 1;
  cudaStream_t stream = nullptr;
  cudaEvent_t stepped = nullptr, rendered = nullptr;
  DeviceArray<double> x, y, z, vx, vy, vz, wx, wy, wz, radius;
  DeviceArray<double> fx, fy, fz, tx, ty, tz;
  DeviceArray<double> spring_x, spring_y, spring_z;
  DeviceArray<uint32_t> id, partner;
  DeviceArray<uint32_t> cell_of, sorted_cell, entries, order, start_of_cell;
  DeviceArray<unsigned char> scratch;
};

CudaSimulation::CudaSimulation(const DemConfig& config, Domain& domain)
    : CudaSimulation(config, domain, jittered_lattice(single_rank(config, domain))) {}

CudaSimulation::CudaSimulation(const DemConfig& config, Domain& domain,
                               const std::vector<InitialParticle>& particles)
    : config_(single_rank(config, domain)), derived_(derive(config)), count_(particles.size()) {
  device_ = std::make_unique<Device>(host_start(config, domain, particles), count_);
}

CudaSimulation::~CudaSimulation() = default;

CUstream_st* CudaSimulation::stream() const { return device_->stream; }

void CudaSimulation::synchronize() const { VKI_CUDA_CHECK(cudaStreamSynchronize(device_->stream)); }

std::size_t CudaSimulation::device_bytes() const { return device_->bytes(); }

void CudaSimulation::step() {
  Device& d = *device_;
  const uint32_t n = static_cast<uint32_t>(count_);
  const ParticleArrays a = d.arrays();
  kernels::compute_cells(n, d.x.data(), d.y.data(), d.z.data(), d.cells, d.cell_of.data(),
                         d.stream);
  kernels::sort_by_cell(d.scratch.data(), d.scratch.bytes(), d.cell_of.data(), d.sorted_cell.data(),
                        d.order.data(), d.entries.data(), n, d.key_bits, d.stream);
  kernels::find_cell_starts(d.sorted_cell.data(), n, d.cell_total, d.start_of_cell.data(),
                            d.stream);
  StepParameters p = d.parameters;
  p.time = time_;
  kernels::compute_forces(n, p, a, d.cells, d.stream);
  kernels::integrate(n, config_.density, derived_.dt, a, d.stream);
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
  VKI_CUDA_CHECK(cudaEventRecord(d.stepped, d.stream));
  VKI_CUDA_CHECK(cudaStreamWaitEvent(stream, d.stepped, 0));
  kernels::write_render_particles(static_cast<uint32_t>(count_), d.arrays(), origin.data(), xyzr,
                                  speed, stream);
  VKI_CUDA_CHECK(cudaEventRecord(d.rendered, stream));
  VKI_CUDA_CHECK(cudaStreamWaitEvent(d.stream, d.rendered, 0));
}

ParticleState CudaSimulation::download() const {
  const Device& d = *device_;
  ParticleState s;
  for (auto [device, host] : {std::pair{&d.x, &s.x},
                              {&d.y, &s.y},
                              {&d.z, &s.z},
                              {&d.vx, &s.vx},
                              {&d.vy, &s.vy},
                              {&d.vz, &s.vz},
                              {&d.wx, &s.wx},
                              {&d.wy, &s.wy},
                              {&d.wz, &s.wz},
                              {&d.radius, &s.radius},
                              {&d.fx, &s.fx},
                              {&d.fy, &s.fy},
                              {&d.fz, &s.fz},
                              {&d.tx, &s.tx},
                              {&d.ty, &s.ty},
                              {&d.tz, &s.tz},
                              {&d.spring_x, &s.spring_x},
                              {&d.spring_y, &s.spring_y},
                              {&d.spring_z, &s.spring_z}}) {
    device->download(*host, d.stream);
  }
  d.id.download(s.id, d.stream);
  d.partner.download(s.contact_partner, d.stream);
  synchronize();
  s.local_count = count_;
  return s;
}

}  // namespace vki::dem
