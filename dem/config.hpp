// DemConfig: every parameter of the soft-sphere DEM scene (particles, contact model, box, gas)
// and the quantities derived from it (damping factor, time step, cell size). Units are SI.
// The vertical axis is z: gravity defaults to -z, the gas blows along +z, and the bed region is
// the slab z < gas.bed_height. validate() rejects bad values with a UsageError naming the field.
#pragma once

#include <array>
#include <cstdint>

namespace vki::dem {

// The fluidizing gas: a weak uniform upflow plus a few Gaussian jets at the bottom that sweep
// back and forth along x, so the bed bubbles and stirs instead of lifting as a block.
struct GasConfig {
  double drag_rate = 12.0;        // 1/s; drag force = m * drag_rate * (u_gas - v); 0: no gas
  double bed_height = 0.12;       // m; the gas acts where z < bed_height
  double upward_velocity = 0.55;  // m/s; uniform upflow everywhere in the bed region
  double jet_velocity = 1.3;      // m/s; extra peak upflow at a jet's centre
  uint32_t jet_count = 3;         // jets evenly spaced along x
  double jet_width = 0.0;         // m; Gaussian sigma in x; 0: box x / (5 * jet_count)
  double jet_sweep = 0.0;         // m; amplitude of a jet's motion in x; 0: its spacing / 3
  double jet_period = 0.25;       // s; period of the jets' sweep
};

struct DemConfig {
  uint32_t particle_count = 20000;  // for the default (lattice) initial condition
  double radius = 1.0e-3;           // m; mean particle radius
  double polydispersity = 0.1;      // radii uniform in radius * [1 - p, 1 + p], 0 <= p < 0.5
  double density = 2500.0;          // kg/m^3
  std::array<double, 3> box = {0.16, 0.04, 0.2};  // m; walls at 0 and box[axis]
  double kn = 100.0;                              // N/m; normal spring stiffness
  double restitution = 0.9;                       // normal coefficient of restitution, 0 < e <= 1
  double kt = 0.0;                                // N/m; tangential stiffness; 0: 2/7 kn
  double friction = 0.3;                          // Coulomb friction coefficient mu >= 0
  std::array<double, 3> gravity = {0.0, 0.0, -9.81};  // m/s^2
  double dt = 0.0;                                    // s; 0: contact time / 20 (see derive())
  GasConfig gas;
  uint64_t seed = 1;  // the initial lattice's jitter and radii
};

// Throws UsageError on the first bad field.
void validate(const DemConfig& config);

// Quantities that follow from a valid configuration.
struct DerivedParameters {
  double min_radius, max_radius;
  // gamma_n = damping_factor * sqrt(m_eff * kn) gives restitution e for a linear spring-dashpot:
  // damping_factor = -2 ln e / sqrt(pi^2 + ln^2 e).
  double damping_factor;
  double kt;
  // Duration of the shortest contact (two smallest spheres): pi / omega_d with
  // omega_d = sqrt(kn / m_eff - (gamma_n / (2 m_eff))^2).
  double contact_time;
  // Default min(contact_time / 20, contact_time * 0.0075 / |ln e|). A contact starts and ends
  // between steps, which errs on the restitution by about 2 |ln e| dt / contact_time (measured:
  // the damping force switches on and off with the contact); the bound keeps that under 1.5%, so
  // strongly damped contacts get shorter steps (e = 0.9: tc / 20, e = 0.8: tc / 30).
  double dt;
  double cell_size;  // the largest diameter: every contact lies within one cell
  double jet_width, jet_sweep;
};

// Validates, then derives.
DerivedParameters derive(const DemConfig& config);

// Mass of a sphere of this radius.
double sphere_mass(const DemConfig& config, double radius);

}  // namespace vki::dem
