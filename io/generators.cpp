// Deterministic procedural particle sets; the formulas are in generators.hpp.
#include "io/generators.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "io/reserve_particles.hpp"
#include "util/error.hpp"

namespace vki {

namespace {

// Uniform in [0, 1) from the top 53 bits, identical wherever mt19937_64 is (unlike
// std::uniform_real_distribution, whose algorithm each standard library picks).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Newton's method for n^(1/3) in plain IEEE arithmetic, so the result rounds the same on every
// platform; std::cbrt's last bit depends on the C library.
double cube_root(double n) {
  int exponent = 0;
  std::frexp(n, &exponent);
  double root = std::ldexp(1.0, exponent / 3 + 1);  // within a factor of 4 of the answer
  // The iteration converges quadratically; the cap only stops a one-ulp oscillation.
  for (int i = 0; i < 100; ++i) {
    const double next = (2 * root + n / (root * root)) / 3;
    if (next == root) break;
    root = next;
  }
  return root;
}

Particles make_particles(std::size_t n, const std::string& source) {
  VKI_REQUIRE(
      n <= kMaxGeneratedParticles, UsageError,
      source << ": " << n << " particles is more than the limit of " << kMaxGeneratedParticles);
  Particles particles;
  particles.source = source;
  reserve_particles(particles, n, true, source);
  return particles;
}

}  // namespace

Particles random_particles(std::size_t n, std::uint64_t seed) {
  Particles particles =
      make_particles(n, "random:" + std::to_string(n) + ":" + std::to_string(seed));
  const double spacing = n == 0 ? 0 : 1 / cube_root(static_cast<double>(n));
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    Sphere sphere{};
    sphere.x = uniform(rng);
    sphere.y = uniform(rng);
    sphere.z = uniform(rng);
    sphere.radius = (0.25 + 0.25 * uniform(rng)) * spacing;
    particles.spheres.push_back(sphere);
    particles.scalar.push_back(sphere.z);
  }
  return particles;
}

Particles lattice_particles(std::size_t nx, std::size_t ny, std::size_t nz) {
  const std::string source =
      "lattice:" + std::to_string(nx) + "," + std::to_string(ny) + "," + std::to_string(nz);
  VKI_REQUIRE(nx >= 1 && ny >= 1 && nz >= 1, UsageError,
              source << ": every dimension must be at least 1");
  // Dividing instead of multiplying keeps the check itself from overflowing.
  VKI_REQUIRE(ny <= kMaxGeneratedParticles / nx && nz <= kMaxGeneratedParticles / (nx * ny),
              UsageError,
              source << ": " << nx << " x " << ny << " x " << nz
                     << " particles is more than the limit of " << kMaxGeneratedParticles);
  Particles particles = make_particles(nx * ny * nz, source);
  const double s = 1.0 / static_cast<double>(std::max({nx, ny, nz}));
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const Sphere sphere{(static_cast<double>(i) + 0.5) * s, (static_cast<double>(j) + 0.5) * s,
                            (static_cast<double>(k) + 0.5) * s, 0.45 * s};
        particles.spheres.push_back(sphere);
        particles.scalar.push_back(sphere.z);
      }
    }
  }
  return particles;
}

Particles sample_particles() {
  constexpr std::size_t kBed = 34000, kPlume = 6000;
  constexpr double kCylinderRadius = 0.5, kHeight = 1.6, kBedHeight = 0.8;
  Particles particles = make_particles(kBed + kPlume, "sample");
  std::mt19937_64 rng(2024);
  for (std::size_t i = 0; i < kBed + kPlume; ++i) {
    const double r = 0.010 + 0.008 * uniform(rng);
    const double height_draw = uniform(rng);
    double a = 0, b = 0;
    do {
      a = 2 * uniform(rng) - 1;
      b = 2 * uniform(rng) - 1;
    } while (a * a + b * b > 1);
    const double noise = uniform(rng);

    double z = 0, reach = 0;
    if (i < kBed) {
      z = r + (kBedHeight - r) * height_draw;
      reach = kCylinderRadius - r;
    } else {
      const double t = 1 - std::sqrt(std::sqrt(height_draw));
      z = kBedHeight + (kHeight - kBedHeight - r) * t;
      reach = (kCylinderRadius - r) * (1 - 0.5 * t);
    }
    const Sphere sphere{reach * a, reach * b, z, r};
    const double rho = std::sqrt(sphere.x * sphere.x + sphere.y * sphere.y);
    particles.spheres.push_back(sphere);
    particles.scalar.push_back(0.55 * z / kHeight + 0.15 * (1 - rho / kCylinderRadius) +
                               0.30 * noise);
  }
  return particles;
}

}  // namespace vki
