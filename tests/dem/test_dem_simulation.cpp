// Whole simulations on one rank: damping drains the kinetic energy of a granular gas without gas
// flow, the gas jets keep a bed in motion, runs are deterministic (seed, thread count), and the
// renderer view carries every owned particle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/simulation.hpp"
#include "dem/to_particles.hpp"
#include "tests/dem/agitated_lattice.hpp"

namespace vki::dem {
namespace {

DemConfig small_bed() {
  DemConfig c;
  c.particle_count = 1000;
  c.box = {0.03, 0.02, 0.06};
  c.gas.bed_height = 0.04;
  return c;
}

TEST(Simulation, KineticEnergyDecaysWithoutGas) {
  DemConfig c = small_bed();
  c.gravity = {0.0, 0.0, 0.0};
  c.gas.drag_rate = 0.0;
  c.restitution = 0.7;
  SingleRankDomain domain;
  Simulation sim(c, domain, 2, agitated_lattice(c, 0.2, 12345));
  const double initial = sim.kinetic_energy();
  ASSERT_GT(initial, 0.0);
  // Quarter by quarter the energy falls, to under a quarter of the start (collisions every few
  // hundred steps at this density: each loses 1 - e^2 = 51% of the normal part).
  double previous = initial;
  for (int quarter = 0; quarter < 4; ++quarter) {
    sim.advance(1000);
    const double energy = sim.kinetic_energy();
    EXPECT_LT(energy, previous) << "quarter " << quarter;
    previous = energy;
  }
  EXPECT_LT(previous, 0.25 * initial);
  EXPECT_EQ(sim.global_count(), c.particle_count);
}

// Settled under gravity, a bed without gas comes to rest; the jets keep it moving.
TEST(Simulation, GasJetsKeepTheBedMoving) {
  auto energy_after = [](double drag_rate) {
    DemConfig c = small_bed();
    c.gas.drag_rate = drag_rate;
    SingleRankDomain domain;
    Simulation sim(c, domain, 2);
    sim.advance(5000);
    const double mass = c.particle_count * sphere_mass(c, c.radius);
    return sim.kinetic_energy() / mass;  // per unit mass: v^2 / 2
  };
  const double still = energy_after(0.0), stirred = energy_after(small_bed().gas.drag_rate);
  EXPECT_LT(still, 1e-4);    // rms speed below 1.4 cm/s
  EXPECT_GT(stirred, 2e-3);  // rms speed above 6 cm/s
}

void expect_same_state(const ParticleState& a, const ParticleState& b) {
  ASSERT_EQ(a.local_count, b.local_count);
  for (std::size_t i = 0; i < a.local_count; ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    ASSERT_EQ(a.x[i], b.x[i]) << "particle " << a.id[i];
    ASSERT_EQ(a.vz[i], b.vz[i]) << "particle " << a.id[i];
    ASSERT_EQ(a.wy[i], b.wy[i]) << "particle " << a.id[i];
  }
}

// Each particle's force is summed in id order whatever the thread split: bit-identical runs.
TEST(Simulation, DeterministicAcrossThreadCounts) {
  const DemConfig c = small_bed();
  SingleRankDomain domain;
  Simulation one(c, domain, 1), two(c, domain, 2), three(c, domain, 3);
  one.advance(400);
  two.advance(400);
  three.advance(400);
  expect_same_state(one.state(), two.state());
  expect_same_state(one.state(), three.state());
}

TEST(Simulation, SeedChangesTheLattice) {
  DemConfig a = small_bed(), b = small_bed();
  b.seed = 2;
  const auto pa = jittered_lattice(a), pb = jittered_lattice(b), pa2 = jittered_lattice(a);
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(pa[7].x, pa2[7].x);
  EXPECT_NE(pa[7].x, pb[7].x);
  EXPECT_NE(pa[7].radius, pb[7].radius);
}

TEST(Simulation, ParticlesForTheRenderer) {
  const DemConfig c = small_bed();
  SingleRankDomain domain;
  Simulation sim(c, domain, 1);
  sim.advance(10);
  const Particles p = to_particles(sim);
  ASSERT_EQ(p.size(), sim.local_count());
  ASSERT_EQ(p.global_index.size(), p.size());
  ASSERT_EQ(p.scalar.size(), p.size());
  const ParticleState& s = sim.state();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.spheres[i].x, s.x[i]);
    EXPECT_EQ(p.spheres[i].radius, s.radius[i]);
    EXPECT_EQ(p.global_index[i], s.id[i]);
    EXPECT_DOUBLE_EQ(p.scalar[i],
                     std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]));
  }
}

}  // namespace
}  // namespace vki::dem
