// Room for n particles in host memory, or a UsageError that says how much was asked for: the
// readers and generators know the count before they read, so a scene too large for the host
// fails at once with its size, instead of as a bare std::bad_alloc halfway through.
#pragma once

#include <cstdint>
#include <string>

#include "io/particles.hpp"

namespace vki {

void reserve_particles(Particles& particles, std::uint64_t n, bool with_scalar,
                       const std::string& source);

}  // namespace vki
