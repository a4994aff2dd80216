// The fluidizing gas: an upward velocity field in the bed region (z < bed_height) made of a
// uniform upflow plus Gaussian jets that sweep along x and pulse in time, and the linear drag
// it exerts, m * drag_rate * (u_gas - v). Drag on the relative velocity both lifts and damps, so
// the moving jets stir the bed. Inline so a CUDA backend evaluates the same field.
#pragma once

#include <cstdint>

#include "dem/portable.hpp"

namespace vki::dem {

struct GasField {
  double drag_rate;  // 0: no gas
  double bed_height;
  double upward_velocity, jet_velocity;
  double jet_width, jet_sweep, jet_period;
  double box_x;
  uint32_t jet_count;
};

// The vertical gas velocity at (x, z) and time t; 0 above the bed region.
VKI_DEM_HD inline double gas_upflow(const GasField& gas, double x, double z, double t) {
  if (z >= gas.bed_height) return 0.0;
  const double two_pi = 6.283185307179586;
  const double spacing = gas.box_x / (gas.jet_count > 0 ? gas.jet_count : 1);
  double u = gas.upward_velocity;
  for (uint32_t k = 0; k < gas.jet_count; ++k) {
    // Phases differ per jet so the jets neither move nor pulse in lockstep.
    const double phase = 2.4 * k;
    const double centre =
        (k + 0.5) * spacing + gas.jet_sweep * sin(two_pi * t / gas.jet_period + phase);
    const double pulse = 0.65 + 0.35 * sin(two_pi * t / (0.6 * gas.jet_period) + 1.7 * phase);
    const double d = (x - centre) / gas.jet_width;
    u += gas.jet_velocity * pulse * exp(-0.5 * d * d);
  }
  return u;
}

// Drag force on a particle of mass m at position p with velocity v.
VKI_DEM_HD inline Vec3 gas_drag(const GasField& gas, double m, Vec3 p, Vec3 v, double t) {
  if (gas.drag_rate == 0.0 || p.z >= gas.bed_height) return {0.0, 0.0, 0.0};
  const Vec3 u = {0.0, 0.0, gas_upflow(gas, p.x, p.z, t)};
  return (u - v) * (m * gas.drag_rate);
}

}  // namespace vki::dem
