#include "dem/config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/particle_state.hpp"
#include "util/error.hpp"

namespace vki::dem {
namespace {

bool positive(double value) { return std::isfinite(value) && value > 0.0; }
bool non_negative(double value) { return std::isfinite(value) && value >= 0.0; }

double damping_factor_for(double restitution) {
  const double log_e = std::log(restitution);
  return -2.0 * log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

void validate_gas(const GasConfig& gas) {
  VKI_REQUIRE(non_negative(gas.drag_rate), UsageError,
              "dem: gas.drag_rate must be >= 0 (1/s), got " << gas.drag_rate);
  VKI_REQUIRE(non_negative(gas.bed_height), UsageError,
              "dem: gas.bed_height must be >= 0 (m), got " << gas.bed_height);
  VKI_REQUIRE(std::isfinite(gas.upward_velocity) && std::isfinite(gas.jet_velocity), UsageError,
              "dem: gas velocities must be finite, got " << gas.upward_velocity << " and "
                                                         << gas.jet_velocity);
  VKI_REQUIRE(gas.jet_count <= 64, UsageError,
              "dem: gas.jet_count must be at most 64, got " << gas.jet_count);
  VKI_REQUIRE(non_negative(gas.jet_width) && non_negative(gas.jet_sweep), UsageError,
              "dem: gas.jet_width and gas.jet_sweep must be >= 0 (m), got "
                  << gas.jet_width << " and " << gas.jet_sweep);
  VKI_REQUIRE(positive(gas.jet_period), UsageError,
              "dem: gas.jet_period must be > 0 (s), got " << gas.jet_period);
}

}  // namespace

void validate(const DemConfig& config) {
  VKI_REQUIRE(
      config.particle_count <= kFirstWallId, UsageError,
      "dem: particle_count must be at most " << kFirstWallId << ", got " << config.particle_count);
  VKI_REQUIRE(positive(config.radius), UsageError,
              "dem: radius must be > 0 (m), got " << config.radius);
  VKI_REQUIRE(std::isfinite(config.polydispersity) && config.polydispersity >= 0.0 &&
                  config.polydispersity < 0.5,
              UsageError, "dem: polydispersity must be in [0, 0.5), got " << config.polydispersity);
  VKI_REQUIRE(positive(config.density), UsageError,
              "dem: density must be > 0 (kg/m^3), got " << config.density);
  for (int axis = 0; axis < 3; ++axis) {
    VKI_REQUIRE(positive(config.box[axis]) &&
                    config.box[axis] >= 2.0 * config.radius * (1.0 + config.polydispersity),
                UsageError,
                "dem: box[" << axis << "] must be at least one particle diameter, got "
                            << config.box[axis] << " m");
    VKI_REQUIRE(std::isfinite(config.gravity[axis]), UsageError,
                "dem: gravity[" << axis << "] must be finite, got " << config.gravity[axis]);
  }
  VKI_REQUIRE(positive(config.kn), UsageError, "dem: kn must be > 0 (N/m), got " << config.kn);
  VKI_REQUIRE(
      std::isfinite(config.restitution) && config.restitution > 0.0 && config.restitution <= 1.0,
      UsageError, "dem: restitution must be in (0, 1], got " << config.restitution);
  VKI_REQUIRE(non_negative(config.kt), UsageError,
              "dem: kt must be >= 0 (N/m; 0 picks 2/7 kn), got " << config.kt);
  VKI_REQUIRE(non_negative(config.friction), UsageError,
              "dem: friction must be >= 0, got " << config.friction);
  VKI_REQUIRE(non_negative(config.dt), UsageError,
              "dem: dt must be >= 0 (s; 0 picks one from the contact time), got " << config.dt);
  validate_gas(config.gas);
}

double sphere_mass(const DemConfig& config, double radius) {
  return config.density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

DerivedParameters derive(const DemConfig& config) {
  validate(config);
  DerivedParameters p{};
  p.min_radius = config.radius * (1.0 - config.polydispersity);
  p.max_radius = config.radius * (1.0 + config.polydispersity);
  p.damping_factor = damping_factor_for(config.restitution);
  p.kt = config.kt > 0.0 ? config.kt : config.kn * 2.0 / 7.0;

  const double m_eff = sphere_mass(config, p.min_radius) / 2.0;
  const double beta = p.damping_factor * std::sqrt(m_eff * config.kn) / (2.0 * m_eff);
  const double omega_d = std::sqrt(config.kn / m_eff - beta * beta);
  p.contact_time = std::numbers::pi / omega_d;
  // More than a fifth of a contact per step makes the explicit spring unstable.
  VKI_REQUIRE(config.dt <= p.contact_time / 5.0, UsageError,
              "dem: dt " << config.dt << " s exceeds a fifth of the contact time " << p.contact_time
                         << " s; lower dt or kn, or set dt = 0");
  const double restitution_bound = 0.0075 / std::max(-std::log(config.restitution), 1e-300);
  p.dt = config.dt > 0.0 ? config.dt : p.contact_time * std::min(1.0 / 20.0, restitution_bound);
  p.cell_size = 2.0 * p.max_radius;

  const uint32_t jets = config.gas.jet_count;
  const double spacing = jets > 0 ? config.box[0] / jets : config.box[0];
  p.jet_width = config.gas.jet_width > 0.0 ? config.gas.jet_width : spacing / 5.0;
  p.jet_sweep = config.gas.jet_sweep > 0.0 ? config.gas.jet_sweep : spacing / 3.0;
  return p;
}

}  // namespace vki::dem
