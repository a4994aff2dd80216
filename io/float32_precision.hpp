// What float32 input costs in position: float32 values near a coordinate c lie 2^(e - 23) apart
// (e the binary exponent of c), so far from the origin every center was rounded by up to half
// that step on each axis before vkinsitu widened it to double. Where the step is no longer small
// against the spheres, the image changes (the float32 scene 10^6 from the origin of
// test_extremes differs from the float64 one in ~23% of its ID pixels), and the tool says so
// rather than render it silently.
#pragma once

#include <optional>
#include <string>

#include "io/particles.hpp"
#include "io/sphere_extent.hpp"

namespace vki {

struct Float32Precision {
  double largest_coordinate = 0;  // the largest |x|, |y| or |z| of a drawable sphere
  double position_step = 0;       // float32 spacing there
  double mean_radius = 0;         // of the drawable spheres
  // The step against the mean radius: above 1% the rounding visibly moves sphere edges
  // (`degraded`), and the remedy is float64 input or coordinates nearer the origin.
  static constexpr double kDegradedAbove = 0.01;  // step_per_radius
  double step_per_radius() const { return position_step / mean_radius; }
  bool degraded() const { return step_per_radius() > kDegradedAbove; }
  // Ranks compare their roundings by this: what an image lost is bounded by its worst share.
  bool coarser_than(const std::optional<Float32Precision>& other) const {
    return !other || step_per_radius() > other->step_per_radius();
  }
};

// nullopt unless the input was float32 and holds a drawable sphere.
std::optional<Float32Precision> float32_precision(const Particles& particles);
// The same from their extent, when it is computed anyway.
std::optional<Float32Precision> float32_precision(const SphereExtent& extent,
                                                  bool input_was_float32);

// The same from a reduction done elsewhere (the GPU's, for particles in CUDA memory): the
// largest |coordinate| of the drawable spheres, itself a float32 value, and their mean radius.
Float32Precision float32_precision(double largest_coordinate, double mean_radius);

// One line for stderr, naming the numbers and the remedy.
std::string float32_warning(const Float32Precision& p, const std::string& source);

}  // namespace vki
