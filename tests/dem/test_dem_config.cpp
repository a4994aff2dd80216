// DemConfig validation (every bad value is a UsageError naming the field) and the derived
// quantities: damping from restitution, the default time step, the cell size.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "dem/config.hpp"
#include "dem/domain.hpp"
#include "dem/initial_condition.hpp"
#include "dem/simulation.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

void expect_usage_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << fragment << "'";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

void expect_bad(const std::function<void(DemConfig&)>& edit, const std::string& fragment) {
  DemConfig c;
  edit(c);
  expect_usage_error([&] { validate(c); }, fragment);
}

TEST(DemConfig, DefaultIsValid) { EXPECT_NO_THROW(validate(DemConfig{})); }

TEST(DemConfig, BadValuesNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_bad([](DemConfig& c) { c.radius = 0.0; }, "radius");
  expect_bad([&](DemConfig& c) { c.radius = nan; }, "radius");
  expect_bad([](DemConfig& c) { c.polydispersity = 0.5; }, "polydispersity");
  expect_bad([](DemConfig& c) { c.polydispersity = -0.1; }, "polydispersity");
  expect_bad([](DemConfig& c) { c.density = -1.0; }, "density");
  expect_bad([](DemConfig& c) { c.box[1] = 1e-4; }, "box[1]");
  expect_bad([](DemConfig& c) { c.kn = 0.0; }, "kn");
  expect_bad([](DemConfig& c) { c.restitution = 0.0; }, "restitution");
  expect_bad([](DemConfig& c) { c.restitution = 1.5; }, "restitution");
  expect_bad([](DemConfig& c) { c.kt = -1.0; }, "kt");
  expect_bad([](DemConfig& c) { c.friction = -0.1; }, "friction");
  expect_bad([&](DemConfig& c) { c.gravity[2] = nan; }, "gravity[2]");
  expect_bad([](DemConfig& c) { c.dt = -1.0; }, "dt");
  expect_bad([](DemConfig& c) { c.gas.drag_rate = -1.0; }, "drag_rate");
  expect_bad([](DemConfig& c) { c.gas.jet_period = 0.0; }, "jet_period");
  expect_bad([](DemConfig& c) { c.gas.jet_count = 1000; }, "jet_count");
  expect_bad([](DemConfig& c) { c.particle_count = 0xFFFFFFFFu; }, "particle_count");
}

TEST(DemConfig, TooLargeTimeStepIsRejected) {
  DemConfig c;
  c.dt = 1.0;
  expect_usage_error([&] { derive(c); }, "contact time");
}

TEST(DemConfig, DerivedQuantities) {
  DemConfig c;
  c.restitution = 0.5;
  const DerivedParameters p = derive(c);
  const double log_e = std::log(0.5);
  EXPECT_DOUBLE_EQ(p.damping_factor,
                   -2.0 * log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e));
  EXPECT_DOUBLE_EQ(p.cell_size, 2.0 * c.radius * (1.0 + c.polydispersity));
  EXPECT_DOUBLE_EQ(p.kt, c.kn * 2.0 / 7.0);
  EXPECT_LE(p.dt, p.contact_time / 20.0);
  EXPECT_GT(p.dt, p.contact_time / 200.0);
  // Undamped contact time of two smallest spheres, pi sqrt(m_eff / kn), is a lower bound.
  const double m_eff = sphere_mass(c, p.min_radius) / 2.0;
  EXPECT_GT(p.contact_time, std::numbers::pi * std::sqrt(m_eff / c.kn));
}

TEST(DemConfig, TooManyParticlesForTheBox) {
  DemConfig c;
  c.particle_count = 2000000;
  expect_usage_error([&] { jittered_lattice(c); }, "enlarge the box");
}

TEST(Simulation, RejectsBadSetups) {
  DemConfig c;
  c.particle_count = 100;
  SingleRankDomain domain;
  expect_usage_error([&] { Simulation(c, domain, 0); }, "thread count");
  expect_usage_error(
      [&] {
        Simulation(c, domain, 1, {{-0.01, 0.01, 0.01, 0, 0, 0, c.radius}});
      },
      "outside the box");
  expect_usage_error(
      [&] {
        Simulation(c, domain, 1, {{0.01, 0.01, 0.01, 0, 0, 0, 1.0}});
      },
      "radius");
}

// A domain of many ranks with no messaging, enough for the constructor's checks.
class ManyRanks final : public Domain {
 public:
  explicit ManyRanks(int ranks) : ranks_(ranks) {}
  int rank() const override { return 0; }
  int size() const override { return ranks_; }
  std::vector<double> exchange_with_neighbours(const std::vector<double>&,
                                               const std::vector<double>&) override {
    return {};
  }
  double sum(double v) override { return v; }
  uint64_t sum(uint64_t v) override { return v; }

 private:
  int ranks_;
};

TEST(Simulation, RejectsSlabsThinnerThanACell) {
  DemConfig c;
  c.particle_count = 100;
  ManyRanks domain(1000);
  expect_usage_error([&] { Simulation(c, domain, 1); }, "thinner than one cell");
}

}  // namespace
}  // namespace vki::dem
