#include "io/float32_precision.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vki {

std::optional<Float32Precision> float32_precision(const Particles& particles) {
  if (!particles.input_was_float32) return std::nullopt;
  double largest = 0, radius_sum = 0;
  uint64_t count = 0;
  for (const Sphere& s : particles.spheres) {
    if (!drawable(s)) continue;
    largest = std::max({largest, std::abs(s.x), std::abs(s.y), std::abs(s.z)});
    radius_sum += s.radius;
    ++count;
  }
  if (count == 0) return std::nullopt;
  return float32_precision(largest, radius_sum / double(count));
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
