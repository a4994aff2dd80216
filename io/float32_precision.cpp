#include "io/float32_precision.hpp"

#include <cmath>
#include <sstream>

namespace vki {

std::optional<Float32Precision> float32_precision(const Particles& particles) {
  if (!particles.input_was_float32) return std::nullopt;
  return float32_precision(sphere_extent(particles.spheres), true);
}

std::optional<Float32Precision> float32_precision(const SphereExtent& extent,
                                                  bool input_was_float32) {
  if (!input_was_float32 || extent.drawable == 0) return std::nullopt;
  return float32_precision(extent.largest_coordinate, extent.radius_sum / double(extent.drawable));
}

Float32Precision float32_precision(double largest_coordinate, double mean_radius) {
  Float32Precision p;
  p.largest_coordinate = largest_coordinate;
  // Every input value was a float32, so `largest` is one: its exponent gives the spacing.
  p.position_step =
      largest_coordinate > 0 ? std::ldexp(1.0, std::ilogb(float(largest_coordinate)) - 23) : 0;
  p.mean_radius = mean_radius;
  return p;
}

std::string float32_warning(const Float32Precision& p, const std::string& source) {
  std::ostringstream s;
  s.precision(3);
  s << "vkinsitu: warning: " << source << " holds float32 positions as far as "
    << p.largest_coordinate << " from the origin, where float32 values lie " << p.position_step
    << " apart: " << p.step_per_radius() << " times the mean radius " << p.mean_radius
    << ", so the spheres were moved by up to half that before rendering; give float64 "
       "positions, or coordinates nearer the origin, for an exact image";
  return s.str();
}

}  // namespace vki
