#include "dem/cpu_backend.hpp"

#include <algorithm>
#include <thread>
#include <vector>

#include "util/error.hpp"

namespace vki::dem {
namespace {

// Calls body(first, last) on `threads` contiguous blocks of [0, count), the first block on the
// calling thread.
template <typename Body>
void parallel_blocks(std::size_t count, unsigned threads, const Body& body) {
  const std::size_t blocks = std::max<std::size_t>(1, std::min<std::size_t>(threads, count / 256));
  if (blocks == 1) {
    body(std::size_t{0}, count);
    return;
  }
  std::vector<std::jthread> workers;
  workers.reserve(blocks - 1);
  for (std::size_t b = 1; b < blocks; ++b) {
    workers.emplace_back([&, b] { body(count * b / blocks, count * (b + 1) / blocks); });
  }
  body(std::size_t{0}, count / blocks);
}

}  // namespace

ParticleArrays arrays_of(ParticleState& s) {
  return {s.x.data(),        s.y.data(),        s.z.data(),
          s.vx.data(),       s.vy.data(),       s.vz.data(),
          s.wx.data(),       s.wy.data(),       s.wz.data(),
          s.radius.data(),   s.id.data(),       s.fx.data(),
          s.fy.data(),       s.fz.data(),       s.tx.data(),
          s.ty.data(),       s.tz.data(),       s.contact_partner.data(),
          s.spring_x.data(), s.spring_y.data(), s.spring_z.data()};
}

CpuBackend::CpuBackend(unsigned threads) : threads_(threads) {
  VKI_REQUIRE(threads >= 1 && threads <= 1024, UsageError,
              "dem: thread count must be in [1, 1024], got " << threads);
}

void CpuBackend::compute_forces(const StepParameters& p, ParticleState& state,
                                const CellList& cells) const {
  state.size_forces();
  const ParticleArrays a = arrays_of(state);
  const CellView view = cells.view();
  parallel_blocks(state.local_count, threads_, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) particle_force(static_cast<uint32_t>(i), p, a, view);
  });
}

void CpuBackend::integrate(double density, double dt, ParticleState& state) const {
  const ParticleArrays a = arrays_of(state);
  parallel_blocks(state.local_count, threads_, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i)
      integrate_particle(static_cast<uint32_t>(i), density, dt, a);
  });
}

}  // namespace vki::dem
