// The CUDA backend against the CPU backend: the same scene gives the same trajectories (bit for
// bit without gas, to the last bits of the device's sin/exp with the gas jets on), head-on and
// wall collisions rebound with the set restitution, the renderer export carries the state, and
// a bad buffer is refused. Without a CUDA device the GPU tests report SKIPPED (several ranks:
// test_dem_mpi_cuda.cpp).
#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "dem/cuda/cuda_simulation.hpp"
#include "dem/cuda/device_array.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/agitated_lattice.hpp"

namespace vki::dem {
namespace {

bool cuda_present() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

#define SKIP_WITHOUT_CUDA()                                                               \
  do {                                                                                    \
    if (!cuda_present())                                                                  \
      GTEST_SKIP() << "no CUDA device: cudaGetDeviceCount found none (GPU test skipped)"; \
  } while (0)

// 2000 particles in 20 lattice layers, the lower two thirds of the box in the gas bed.
DemConfig small_bed() {
  DemConfig c;
  c.particle_count = 2000;
  c.box = {0.03, 0.02, 0.06};
  c.gas.bed_height = 0.04;
  return c;
}

struct Difference {
  double position = 0.0;      // max |x_gpu - x_cpu| / radius over particles and axes
  double velocity = 0.0;      // max |v_gpu - v_cpu|, m/s
  double angular = 0.0;       // max |w_gpu - w_cpu|, rad/s
  std::size_t differing = 0;  // particles whose position, velocity or spin differ in any bit
};

Difference compare(const ParticleState& cpu, const ParticleState& gpu) {
  Difference d;
  for (std::size_t i = 0; i < cpu.local_count; ++i) {
    const double dx[3] = {gpu.x[i] - cpu.x[i], gpu.y[i] - cpu.y[i], gpu.z[i] - cpu.z[i]};
    const double dv[3] = {gpu.vx[i] - cpu.vx[i], gpu.vy[i] - cpu.vy[i], gpu.vz[i] - cpu.vz[i]};
    const double dw[3] = {gpu.wx[i] - cpu.wx[i], gpu.wy[i] - cpu.wy[i], gpu.wz[i] - cpu.wz[i]};
    bool same = true;
    for (int k = 0; k < 3; ++k) {
      d.position = std::max(d.position, std::abs(dx[k]) / cpu.radius[i]);
      d.velocity = std::max(d.velocity, std::abs(dv[k]));
      d.angular = std::max(d.angular, std::abs(dw[k]));
      same = same && dx[k] == 0.0 && dv[k] == 0.0 && dw[k] == 0.0;
    }
    if (!same) ++d.differing;
  }
  return d;
}

// Runs the scene on both backends and reports how far the GPU ends from the CPU.
Difference run_both(const DemConfig& c, const std::vector<InitialParticle>& particles, int steps) {
  SingleRankDomain domain;
  Simulation cpu(c, domain, 2, particles);
  CudaSimulation gpu(c, domain, particles);
  cpu.advance(steps);
  gpu.advance(steps);
  EXPECT_EQ(gpu.cell_entries_out_of_id_order(), 0u);
  const ParticleState g = gpu.download();
  EXPECT_EQ(g.local_count, cpu.local_count());
  EXPECT_EQ(g.id, std::vector<uint32_t>(cpu.state().id.begin(),
                                        cpu.state().id.begin() + cpu.local_count()));
  const Difference d = compare(cpu.state(), g);
  std::printf(
      "[ measure  ] %d steps: max |dx|/r = %.3g, max |dv| = %.3g m/s, max |dw| = %.3g "
      "rad/s, %zu of %zu particles differ in some bit\n",
      steps, d.position, d.velocity, d.angular, d.differing, cpu.local_count());
  return d;
}

TEST(DemCuda, MatchesCpuWithGasJets) {
  SKIP_WITHOUT_CUDA();
  const DemConfig c = small_bed();
  const Difference d = run_both(c, agitated_lattice(c, 0.2, 777), 200);
  // The device's sin and exp (the jets) differ from glibc's in the last bit or two, ~1e-16 of
  // the gas velocity; contacts amplify such differences over the collisions of 200 steps. On an
  // H200 the worst particle ended 7e-15 r apart (13% of particles differ in some bit): the bound
  // leaves four orders of magnitude for another device's math library or a chaotic outlier, and
  // still sits far below anything a frame shows (1e-10 r is 0.1 nm here).
  EXPECT_LT(d.position, 1e-10);
  EXPECT_LT(d.velocity, 1e-10);
}

TEST(DemCuda, MatchesCpuBitForBitWithoutGas) {
  SKIP_WITHOUT_CUDA();
  DemConfig c = small_bed();
  c.gas.drag_rate = 0.0;
  // Without gas every operation is +, -, *, /, sqrt, floor or fabs, correctly rounded on both
  // (no FMA contraction on either side), and sums run in the same order: equal bits.
  const Difference d = run_both(c, agitated_lattice(c, 0.2, 777), 200);
  EXPECT_EQ(d.differing, 0u) << "max |dx|/r = " << d.position;
}

// Steps both pairs until they have touched and separated again; e = v_rel after / before.
template <typename Positions>
void step_through_contact(const char* backend, double reach, const Positions& x_of,
                          const std::function<void()>& step) {
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    step();
    const auto [x0, x1] = x_of();
    const double gap = std::abs(x1 - x0) - reach;
    touched = touched || gap < 0.0;
    if (touched && gap > 0.0) return;
  }
  FAIL() << backend << ": the collision never ended";
}

TEST(DemCuda, HeadOnRestitutionMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  for (double restitution : {0.6, 0.9}) {
    DemConfig c;
    c.box = {0.05, 0.05, 0.05};
    c.polydispersity = 0.2;
    c.restitution = restitution;
    c.gravity = {0.0, 0.0, 0.0};
    c.gas.drag_rate = 0.0;
    const double r0 = c.radius * 0.9, r1 = r0 * 1.3, speed = 0.2;
    const std::vector<InitialParticle> pair = {
        {0.025 - r0 - 5e-5, 0.025, 0.025, speed, 0.0, 0.0, r0},
        {0.025 + r1 + 5e-5, 0.025, 0.025, -speed, 0.0, 0.0, r1}};
    SingleRankDomain domain;
    Simulation cpu(c, domain, 1, pair);
    CudaSimulation gpu(c, domain, pair);
    step_through_contact(
        "cpu", r0 + r1,
        [&] {
          return std::pair{cpu.state().x[0], cpu.state().x[1]};
        },
        [&] { cpu.step(); });
    ParticleState g;
    step_through_contact(
        "cuda", r0 + r1,
        [&] {
          return std::pair{g.x[0], g.x[1]};
        },
        [&] {
          gpu.step();
          g = gpu.download();
        });
    const double measured = (g.vx[1] - g.vx[0]) / (2.0 * speed);
    EXPECT_NEAR(measured, restitution, 0.02 * restitution);
    EXPECT_EQ(gpu.step_count(), cpu.step_count()) << "the contact lasted a different time";
    EXPECT_EQ(g.vx[0], cpu.state().vx[0]) << "e = " << restitution;
    EXPECT_EQ(g.vy[0], 0.0);  // head on: nothing leaves the line of centres
  }
}

TEST(DemCuda, WallRestitution) {
  SKIP_WITHOUT_CUDA();
  for (double restitution : {0.4, 1.0}) {
    DemConfig c;
    c.box = {0.05, 0.05, 0.05};
    c.restitution = restitution;
    c.gravity = {0.0, 0.0, 0.0};
    c.gas.drag_rate = 0.0;
    const double r = c.radius, speed = 0.3;
    SingleRankDomain domain;
    CudaSimulation gpu(c, domain, {{0.025, 0.025, r + 1e-4, 0.0, 0.0, -speed, r}});
    bool touched = false;
    ParticleState g = gpu.download();
    for (int s = 0; s < 100000 && !(touched && g.z[0] > r); ++s) {
      gpu.step();
      g = gpu.download();
      touched = touched || g.z[0] < r;
    }
    ASSERT_TRUE(touched);
    EXPECT_NEAR(g.vz[0] / speed, restitution, 0.02 * restitution);
  }
}

TEST(DemCuda, RenderExportMatchesDownload) {
  SKIP_WITHOUT_CUDA();
  const DemConfig c = small_bed();
  SingleRankDomain domain;
  CudaSimulation sim(c, domain, agitated_lattice(c, 0.2, 5));
  sim.advance(50);
  const std::size_t n = sim.local_count();
  DeviceArray<float> xyzr(4 * n), speed(n);
  const std::array<double, 3> origin = {0.01, -0.02, 0.5};
  sim.write_render_particles(xyzr.data(), speed.data(), origin, sim.stream());
  sim.advance(1);  // must wait for the export, not overwrite what it reads
  std::vector<float> got_xyzr, got_speed;
  xyzr.download(got_xyzr, sim.stream());
  speed.download(got_speed, sim.stream());
  sim.synchronize();
  // The state of step 50 is what the export saw: step 51 from a CPU copy would not match.
  SingleRankDomain cpu_domain;
  Simulation cpu(c, cpu_domain, 2, agitated_lattice(c, 0.2, 5));
  cpu.advance(50);
  const ParticleState& s = cpu.state();
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float want[4] = {static_cast<float>(s.x[i] - origin[0]),
                           static_cast<float>(s.y[i] - origin[1]),
                           static_cast<float>(s.z[i] - origin[2]), static_cast<float>(s.radius[i])};
    const float want_speed =
        static_cast<float>(std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]));
    for (int k = 0; k < 4; ++k) {
      // Rounded to float32 from states that agree to ~1e-14 r (see MatchesCpuWithGasJets).
      if (std::abs(got_xyzr[4 * i + k] - want[k]) > 1e-6f * s.radius[i] + 1e-7f * std::abs(want[k]))
        ++mismatches;
    }
    if (std::abs(got_speed[i] - want_speed) > 1e-5f * want_speed + 1e-9f) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u) << "of " << n << " particles";
  // Without a speed buffer only positions are written.
  EXPECT_NO_THROW(sim.write_render_particles(xyzr.data(), nullptr, origin, sim.stream()));
  sim.synchronize();
}

TEST(DemCuda, RenderExportRejectsBadBuffers) {
  SKIP_WITHOUT_CUDA();
  DemConfig c = small_bed();
  c.particle_count = 100;
  SingleRankDomain domain;
  CudaSimulation sim(c, domain);
  DeviceArray<float> xyzr(4 * sim.local_count() + 1);
  EXPECT_THROW(sim.write_render_particles(nullptr, nullptr, {0, 0, 0}, sim.stream()), UsageError);
  EXPECT_THROW(sim.write_render_particles(xyzr.data() + 1, nullptr, {0, 0, 0}, sim.stream()),
               UsageError);
}

TEST(DemCuda, NoDeviceIsAClearError) {
  if (cuda_present()) GTEST_SKIP() << "a CUDA device is present (this checks its absence)";
  SingleRankDomain domain;
  try {
    CudaSimulation sim(small_bed(), domain);
    FAIL() << "constructed without a device";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no CUDA device"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vki::dem
