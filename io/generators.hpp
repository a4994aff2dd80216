// Procedural particle sets for tests, benchmarks and demos. They are bit-for-bit the same on every
// platform: randomness comes from std::mt19937_64 (whose output the standard fixes) turned into
// doubles by u(v) = (v >> 11) * 2^-53, uniform in [0, 1), and the arithmetic is plain IEEE
// (+ - * / sqrt; no libm functions such as cbrt or cos, whose last bits vary between C libraries).
//
// random_particles(N, seed): per particle, four draws in order give
//   x = u1, y = u2, z = u3 (uniform in the unit cube [0,1)^3),
//   radius = (0.25 + 0.25 * u4) * N^(-1/3) (uniform in [0.25, 0.5) times the mean spacing),
//   scalar = z.
// lattice_particles(NX, NY, NZ): with s = 1 / max(NX, NY, NZ), particle i + NX * (j + NY * k)
//   (i fastest) has center ((i + 0.5) s, (j + 0.5) s, (k + 0.5) s), radius 0.45 s, scalar = z.
// sample_particles(): a fluidized-bed reactor, 40 000 particles in the cylinder x^2 + y^2 <= 0.5^2,
//   0 <= z <= 1.6, from seed 2024. Each particle draws, in order, its radius r = 0.010 + 0.008 u,
//   a height draw u_h, a point (a, b) uniform in the unit disk (pairs 2u - 1 until a^2 + b^2 <= 1)
//   and a noise draw u_n. The first 34 000 form the dense bed: z = r + (0.8 - r) u_h, horizontal
//   reach R = 0.5 - r. The last 6 000 form the plume thrown up above it, thinning fast with height:
//   t = 1 - sqrt(sqrt(u_h)) (density 4 (1 - t)^3 on [0, 1]), z = 0.8 + (0.8 - r) t,
//   R = (0.5 - r)(1 - 0.5 t). Then (x, y) = R (a, b), so every sphere lies inside the cylinder,
//   and the pseudo speed scalar = 0.55 z / 1.6 + 0.15 (1 - rho / 0.5) + 0.30 u_n with
//   rho = sqrt(x^2 + y^2) lies in [0, 1], grows with height and is fastest on the axis.
#pragma once

#include <cstddef>
#include <cstdint>

#include "io/particles.hpp"

namespace vki {

// Generators refuse more particles than this (about 64 GiB of spheres) with a UsageError.
inline constexpr std::size_t kMaxGeneratedParticles = 2147483647;  // 2^31 - 1

Particles random_particles(std::size_t n, std::uint64_t seed);
// Each of nx, ny, nz must be at least 1.
Particles lattice_particles(std::size_t nx, std::size_t ny, std::size_t nz);
Particles sample_particles();

}  // namespace vki
