// The particles of one rank as the host sees them: sphere centers and radii in double precision
// (float32 inputs are widened on load), an optional per-particle scalar for colour mapping, and
// the particle's index in the input order (which ID images report).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace vki {

struct Sphere {
  double x, y, z, radius;
};

struct Particles {
  std::vector<Sphere> spheres;
  std::vector<double> scalar;  // empty, or one value per sphere
  bool input_was_float32 = false;
  std::string source;  // the spec or path it came from, for messages

  std::size_t size() const { return spheres.size(); }
  bool has_scalar() const { return !scalar.empty(); }
};

}  // namespace vki
