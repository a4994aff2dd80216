// The contact law against closed-form answers: head-on collisions (sphere-sphere of equal and
// unequal mass, sphere-wall) rebound with the set restitution within 2%, and a sphere sliding on
// the floor ends rolling at 5/7 of its initial speed, as Coulomb friction on a solid sphere must.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/simulation.hpp"

namespace vki::dem {
namespace {

// A large empty box with no gravity and no gas: only the contacts under test act.
DemConfig isolated_config(double restitution) {
  DemConfig c;
  c.radius = 1e-3;
  c.polydispersity = 0.2;
  c.box = {0.05, 0.05, 0.05};
  c.restitution = restitution;
  c.gravity = {0.0, 0.0, 0.0};
  c.gas.drag_rate = 0.0;
  return c;
}

// Steps until the pair has been in contact and separated again.
void run_through_contact(Simulation& sim, double reach) {
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    sim.step();
    const ParticleState& p = sim.state();
    const double gap = std::abs(p.x[1] - p.x[0]) - reach;
    if (gap < 0.0) touched = true;
    if (touched && gap > 0.0) return;
  }
  FAIL() << "the collision never ended";
}

class HeadOn : public testing::TestWithParam<std::tuple<double, double>> {};

// Contacts start and end between steps, so the error depends on where the steps fall: sweep
// the initial gap over one step's travel and hold the worst case to 2%.
TEST_P(HeadOn, RestitutionWithinTwoPercent) {
  const auto [restitution, radius_ratio] = GetParam();
  const DemConfig config = isolated_config(restitution);
  const double r0 = config.radius * 0.9, r1 = r0 * radius_ratio;
  const double speed = 0.2, step_travel = 2.0 * speed * derive(config).dt;
  for (int phase = 0; phase < 8; ++phase) {
    const double gap = 1e-4 + step_travel * phase / 8.0;
    const std::vector<InitialParticle> pair = {
        {0.025 - r0 - gap / 2, 0.025, 0.025, speed, 0.0, 0.0, r0},
        {0.025 + r1 + gap / 2, 0.025, 0.025, -speed, 0.0, 0.0, r1}};
    SingleRankDomain domain;
    Simulation sim(config, domain, 1, pair);
    run_through_contact(sim, r0 + r1);
    const ParticleState& p = sim.state();
    const double measured = (p.vx[1] - p.vx[0]) / (2.0 * speed);
    EXPECT_NEAR(measured, restitution, 0.02 * restitution) << "gap " << gap;
    // Head on: nothing may leave the line of centres.
    EXPECT_EQ(p.vy[0], 0.0);
    EXPECT_EQ(p.wz[0], 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(EqualAndUnequalMasses, HeadOn,
                         testing::Combine(testing::Values(0.3, 0.6, 0.8, 0.9, 1.0),
                                          testing::Values(1.0, 1.3)));

TEST(WallContact, RestitutionWithinTwoPercent) {
  for (double restitution : {0.4, 0.8, 1.0}) {
    const DemConfig config = isolated_config(restitution);
    const double r = config.radius, speed = 0.3;
    SingleRankDomain domain;
    Simulation sim(config, domain, 1, {{0.025, 0.025, r + 1e-4, 0.0, 0.0, -speed, r}});
    bool touched = false;
    for (int s = 0; s < 100000 && !(touched && sim.state().z[0] > r); ++s) {
      sim.step();
      touched = touched || sim.state().z[0] < r;
    }
    ASSERT_TRUE(touched);
    EXPECT_NEAR(sim.state().vz[0] / speed, restitution, 0.02 * restitution);
  }
}

TEST(Friction, SlidingSphereEndsRollingAtFiveSevenths) {
  DemConfig config = isolated_config(0.5);
  config.gravity = {0.0, 0.0, -9.81};
  config.friction = 0.4;
  const double r = config.radius, speed = 0.1;
  SingleRankDomain domain;
  // Resting on the floor at its equilibrium overlap, so it does not bounce.
  const double mass = sphere_mass(config, r);
  const double z = r - mass * 9.81 / config.kn;
  Simulation sim(config, domain, 1, {{0.01, 0.025, z, speed, 0.0, 0.0, r}});
  // Sliding lasts 2 v0 / (7 mu g) = 7 ms; run 40 ms.
  sim.advance(static_cast<uint64_t>(0.04 / sim.parameters().dt));
  const ParticleState& p = sim.state();
  EXPECT_NEAR(p.vx[0], 5.0 / 7.0 * speed, 0.02 * 5.0 / 7.0 * speed);
  // Rolling without slipping: the contact point is at rest, v_x = w_y r, but for the small
  // oscillation of the undamped tangential spring.
  EXPECT_NEAR(p.vx[0] - p.wy[0] * r, 0.0, 0.05 * speed);
}

}  // namespace
}  // namespace vki::dem
