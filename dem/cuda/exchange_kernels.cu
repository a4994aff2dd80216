#include <thrust/iterator/counting_iterator.h>

#include <cub/device/device_select.cuh>

#include "cuda_interop/cuda_check.hpp"
#include "dem/cuda/exchange_kernels.hpp"

namespace vki::dem::kernels {
namespace {

constexpr int kBlock = 256;
constexpr std::size_t kGhost = ParticleState::kGhostRecord;
constexpr std::size_t kMigrant = ParticleState::kMigrantRecord;

unsigned blocks_for(uint32_t count) { return (count + kBlock - 1) / kBlock; }

__device__ uint32_t thread_index() { return blockIdx.x * blockDim.x + threadIdx.x; }

void check_launch() { VKI_CUDA_CHECK(cudaGetLastError()); }

// The kinematic fields in record order (x .. wz), radius and id follow.
__device__ double* kinematic(const ParticleArrays& a, int field) {
  double* const fields[9] = {a.x, a.y, a.z, a.vx, a.vy, a.vz, a.wx, a.wy, a.wz};
  return fields[field];
}

__global__ void flag_kernel(uint32_t count, const double* x, double lo, double hi, double width,
                            uint8_t* flag) {
  const uint32_t i = thread_index();
  if (i < count) flag[i] = x[i] < lo + width || x[i] >= hi - width;
}

__global__ void pack_ghosts_kernel(uint32_t count, const uint32_t* selected, ParticleArrays a,
                                   double* records) {
  const uint32_t k = thread_index();
  if (k >= count) return;
  const uint32_t i = selected[k];
  double* r = records + k * kGhost;
  for (int f = 0; f < 9; ++f) r[f] = kinematic(a, f)[i];
  r[9] = a.radius[i];
  r[10] = static_cast<double>(a.id[i]);
}

__global__ void pack_histories_kernel(uint32_t count, const uint32_t* selected, ParticleArrays a,
                                      double* histories) {
  const uint32_t k = thread_index();
  if (k >= count) return;
  const uint32_t i = selected[k];
  for (int s = 0; s < kMaxContacts; ++s) {
    const uint32_t slot = i * kMaxContacts + s;
    double* q = histories + k * kHistoryRecord + 4 * s;
    q[0] = static_cast<double>(a.partner[slot]);
    q[1] = a.spring_x[slot];
    q[2] = a.spring_y[slot];
    q[3] = a.spring_z[slot];
  }
}

__global__ void move_kernel(uint32_t count, const uint32_t* moves, MutableParticles p) {
  const uint32_t k = thread_index();
  if (k >= count) return;
  const uint32_t to = moves[2 * k], from = moves[2 * k + 1];
  for (int f = 0; f < 9; ++f) kinematic(p.a, f)[to] = kinematic(p.a, f)[from];
  p.radius[to] = p.radius[from];
  p.id[to] = p.id[from];
  for (int s = 0; s < kMaxContacts; ++s) {
    const uint32_t d = to * kMaxContacts + s, o = from * kMaxContacts + s;
    p.a.partner[d] = p.a.partner[o];
    p.a.spring_x[d] = p.a.spring_x[o];
    p.a.spring_y[d] = p.a.spring_y[o];
    p.a.spring_z[d] = p.a.spring_z[o];
  }
}

__global__ void unpack_kernel(uint32_t count, const double* records, bool with_history,
                              uint32_t first, MutableParticles p) {
  const uint32_t k = thread_index();
  if (k >= count) return;
  const uint32_t i = first + k;
  const double* r = records + k * (with_history ? kMigrant : kGhost);
  for (int f = 0; f < 9; ++f) kinematic(p.a, f)[i] = r[f];
  p.radius[i] = r[9];
  p.id[i] = static_cast<uint32_t>(r[10]);
  if (!with_history) return;
  for (int s = 0; s < kMaxContacts; ++s) {
    const uint32_t slot = i * kMaxContacts + s;
    const double* q = r + kGhost + 4 * s;
    p.a.partner[slot] = static_cast<uint32_t>(q[0]);
    p.a.spring_x[slot] = q[1];
    p.a.spring_y[slot] = q[2];
    p.a.spring_z[slot] = q[3];
  }
}

}  // namespace

std::size_t select_scratch_bytes(uint32_t capacity) {
  std::size_t bytes = 0;
  VKI_CUDA_CHECK(cub::DeviceSelect::Flagged(
      nullptr, bytes, thrust::counting_iterator<uint32_t>(0), static_cast<const uint8_t*>(nullptr),
      static_cast<uint32_t*>(nullptr), static_cast<uint32_t*>(nullptr), capacity));
  return bytes;
}

void select_edge(void* scratch, std::size_t scratch_bytes, uint32_t count, const double* x,
                 double lo, double hi, double width, uint8_t* flag, uint32_t* selected,
                 uint32_t* selected_count, cudaStream_t stream) {
  if (count == 0) {
    VKI_CUDA_CHECK(cudaMemsetAsync(selected_count, 0, sizeof(uint32_t), stream));
    return;
  }
  flag_kernel<<<blocks_for(count), kBlock, 0, stream>>>(count, x, lo, hi, width, flag);
  check_launch();
  VKI_CUDA_CHECK(cub::DeviceSelect::Flagged(scratch, scratch_bytes,
                                            thrust::counting_iterator<uint32_t>(0), flag, selected,
                                            selected_count, count, stream));
}

void pack_ghosts(uint32_t count, const uint32_t* selected, const ParticleArrays& a, double* records,
                 cudaStream_t stream) {
  if (count == 0) return;
  pack_ghosts_kernel<<<blocks_for(count), kBlock, 0, stream>>>(count, selected, a, records);
  check_launch();
}

void pack_histories(uint32_t count, const uint32_t* selected, const ParticleArrays& a,
                    double* histories, cudaStream_t stream) {
  if (count == 0) return;
  pack_histories_kernel<<<blocks_for(count), kBlock, 0, stream>>>(count, selected, a, histories);
  check_launch();
}

void move_particles(uint32_t count, const uint32_t* moves, const MutableParticles& p,
                    cudaStream_t stream) {
  if (count == 0) return;
  move_kernel<<<blocks_for(count), kBlock, 0, stream>>>(count, moves, p);
  check_launch();
}

void unpack_particles(uint32_t count, const double* records, bool with_history, uint32_t first,
                      const MutableParticles& p, cudaStream_t stream) {
  if (count == 0) return;
  unpack_kernel<<<blocks_for(count), kBlock, 0, stream>>>(count, records, with_history, first, p);
  check_launch();
}

}  // namespace vki::dem::kernels
