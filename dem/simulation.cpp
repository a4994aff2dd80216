#include "dem/simulation.hpp"

#include <cmath>

#include "dem/halo.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

// Validated before any member needs it, identically on every rank (so errors are collective).
DerivedParameters derive_for(const DemConfig& config, const Domain& domain) {
  const DerivedParameters p = derive(config);
  VKI_REQUIRE(config.box[0] / domain.size() >= p.cell_size, UsageError,
              "dem: " << domain.size() << " slabs of a " << config.box[0]
                      << " m box are thinner than one cell (" << p.cell_size
                      << " m, the largest diameter); use fewer ranks or a wider box");
  return p;
}

void check_particle(const InitialParticle& q, std::size_t k, const DemConfig& config,
                    const DerivedParameters& p) {
  // A relative tolerance admits radii computed as radius * (1 +- p) by the caller.
  const double slack = 1e-12 * config.radius;
  VKI_REQUIRE(std::isfinite(q.radius) && q.radius >= p.min_radius - slack &&
                  q.radius <= p.max_radius + slack,
              UsageError,
              "dem: particle " << k << " has radius " << q.radius << " outside the config's ["
                               << p.min_radius << ", " << p.max_radius << "]");
  const double position[3] = {q.x, q.y, q.z};
  for (int axis = 0; axis < 3; ++axis) {
    VKI_REQUIRE(std::isfinite(position[axis]) && position[axis] >= 0.0 &&
                    position[axis] <= config.box[axis],
                UsageError,
                "dem: particle " << k << " lies outside the box (coordinate " << axis << " = "
                                 << position[axis] << ")");
  }
  VKI_REQUIRE(std::isfinite(q.vx) && std::isfinite(q.vy) && std::isfinite(q.vz), UsageError,
              "dem: particle " << k << " has a non-finite velocity");
}

}  // namespace

Simulation::Simulation(const DemConfig& config, Domain& domain, unsigned threads)
    : Simulation(config, domain, threads, jittered_lattice(config)) {}

Simulation::Simulation(const DemConfig& config, Domain& domain, unsigned threads,
                       const std::vector<InitialParticle>& particles)
    : config_(config),
      derived_(derive_for(config, domain)),
      domain_(domain),
      slab_(slab_of(domain.rank(), domain.size(), config.box[0])),
      backend_(threads),
      cells_(config.box, derived_.cell_size, slab_.lo - derived_.cell_size,
             slab_.hi + derived_.cell_size) {
  VKI_REQUIRE(particles.size() < kFirstWallId, UsageError,
              "dem: " << particles.size() << " particles exceed the id range");
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const InitialParticle& q = particles[k];
    check_particle(q, k, config, derived_);
    if (q.x >= slab_.lo && q.x < slab_.hi) {
      state_.add_local(q.x, q.y, q.z, q.vx, q.vy, q.vz, q.radius, static_cast<uint32_t>(k));
    }
  }
}

StepParameters Simulation::step_parameters() const {
  StepParameters p{};
  p.contact = {config_.kn, derived_.kt, config_.friction, derived_.damping_factor, derived_.dt};
  p.density = config_.density;
  for (int axis = 0; axis < 3; ++axis) {
    p.box[axis] = config_.box[axis];
    p.gravity[axis] = config_.gravity[axis];
  }
  const GasConfig& gas = config_.gas;
  p.gas = {gas.drag_rate,    gas.bed_height,     gas.upward_velocity,
           gas.jet_velocity, derived_.jet_width, derived_.jet_sweep,
           gas.jet_period,   config_.box[0],     gas.jet_count};
  p.time = time_;
  return p;
}

void Simulation::step() {
  const Clock::time_point exchange_start = Clock::now();
  migrated_ += migrate(state_, slab_, domain_);
  exchange_halo(state_, slab_, derived_.cell_size, domain_);
  exchange_ms_ += ms_since(exchange_start);
  cells_.build(state_);
  backend_.compute_forces(step_parameters(), state_, cells_);
  backend_.integrate(config_.density, derived_.dt, state_);
  ++steps_;
  time_ = steps_ * derived_.dt;
}

void Simulation::advance(uint64_t steps) {
  for (uint64_t s = 0; s < steps; ++s) step();
}

uint64_t Simulation::global_count() { return domain_.sum(uint64_t{state_.local_count}); }

double Simulation::kinetic_energy() {
  double energy = 0.0;
  for (std::size_t i = 0; i < state_.local_count; ++i) {
    const double r = state_.radius[i];
    const double m = mass_of(config_.density, r);
    const double v2 =
        state_.vx[i] * state_.vx[i] + state_.vy[i] * state_.vy[i] + state_.vz[i] * state_.vz[i];
    const double w2 =
        state_.wx[i] * state_.wx[i] + state_.wy[i] * state_.wy[i] + state_.wz[i] * state_.wz[i];
    energy += 0.5 * m * v2 + 0.5 * (0.4 * m * r * r) * w2;
  }
  return domain_.sum(energy);
}

}  // namespace vki::dem
