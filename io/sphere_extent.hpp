// What the drawable spheres span, in one pass over them (the in situ API asks it every frame): the
// box around them, radii included, for the auto view, and their largest |coordinate| and summed
// radii for the float32 report.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "io/particles.hpp"

namespace vki {

struct SphereExtent {
  glm::dvec3 lo{INFINITY}, hi{-INFINITY};  // infinite (lo > hi) when none is drawable
  double largest_coordinate = 0;           // the largest |x|, |y| or |z| of a center
  double radius_sum = 0;
  uint64_t drawable = 0;
};

SphereExtent sphere_extent(const std::vector<Sphere>& spheres);

}  // namespace vki
