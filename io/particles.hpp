// The particles of one rank as the host sees them: sphere centers and radii in double precision
// (float32 inputs are widened on load), an optional per-particle scalar for colour mapping, and
// the particle's index in the input order (which ID images report).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vki {

struct Sphere {
  double x, y, z, radius;
};

// What the renderers draw: a finite center and a finite positive radius; the rest is skipped
// and counted.
inline bool drawable(const Sphere& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) &&
         std::isfinite(s.radius) && s.radius > 0;
}

struct Particles {
  std::vector<Sphere> spheres;
  std::vector<double> scalar;  // empty, or one value per sphere
  // Each sphere's index in the whole input when this is one rank's share; empty means the
  // position in this set. ID images and ID colours use it, so they do not depend on the split.
  std::vector<uint32_t> global_index;
  bool input_was_float32 = false;
  std::string source;  // the spec or path it came from, for messages

  std::size_t size() const { return spheres.size(); }
  bool has_scalar() const { return !scalar.empty(); }
};

}  // namespace vki
