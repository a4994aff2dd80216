#include "io/reserve_particles.hpp"

#include <new>

#include "util/error.hpp"

namespace vki {

void reserve_particles(Particles& particles, std::uint64_t n, bool with_scalar,
                       const std::string& source) {
  const std::uint64_t each = sizeof(Sphere) + (with_scalar ? sizeof(double) : 0);
  try {
    particles.spheres.reserve(n);
    if (with_scalar) particles.scalar.reserve(n);
  } catch (const std::bad_alloc&) {
    throw UsageError(source + ": " + std::to_string(n) + " particles need " +
                     std::to_string(n * each) + " bytes of host memory (" + std::to_string(each) +
                     " a particle: center, radius" + (with_scalar ? " and scalar" : "") +
                     " in double precision), more than this process could allocate");
  } catch (const std::length_error&) {
    throw UsageError(source + ": " + std::to_string(n) + " particles are more than a host " +
                     "array can hold");
  }
}

}  // namespace vki
