// Tests of the procedural particle sets: pinned first values (so a change of RNG, conversion or
// formula shows up), determinism, the documented ranges and layouts, and the size limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/generators.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

void expect_same(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.spheres[i].x, b.spheres[i].x);
    EXPECT_EQ(a.spheres[i].y, b.spheres[i].y);
    EXPECT_EQ(a.spheres[i].z, b.spheres[i].z);
    EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
  }
  EXPECT_EQ(a.scalar, b.scalar);
}

TEST(Generators, RandomFirstValuesArePinned) {
  const Particles p = random_particles(1000, 1);
  ASSERT_EQ(p.size(), 1000u);
  // Hexadecimal literals pin every bit; x0 is (2469588189546311528 >> 11) * 2^-53, that
  // number being the first output of std::mt19937_64(1).
  EXPECT_EQ(p.spheres[0].x, 0x1.122deafddb434p-3);
  EXPECT_EQ(p.spheres[0].y, 0x1.175c928118c7cp-3);
  EXPECT_EQ(p.spheres[0].z, 0x1.ce0b479deb99p-2);
  EXPECT_EQ(p.spheres[0].radius, 0x1.a236266f2856p-6);
  EXPECT_EQ(p.spheres[1].x, 0x1.6751d5cbb3f18p-2);
}

TEST(Generators, RandomIsDeterministicPerSeed) {
  expect_same(random_particles(500, 42), random_particles(500, 42));
  EXPECT_NE(random_particles(10, 1).spheres[0].x, random_particles(10, 2).spheres[0].x);
  // A prefix of a larger set has the same centers: the draws do not depend on N.
  EXPECT_EQ(random_particles(10, 3).spheres[9].y, random_particles(20, 3).spheres[9].y);
}

TEST(Generators, RandomStaysInDocumentedRanges) {
  for (std::size_t n : {1u, 7u, 8u, 5000u}) {
    const Particles p = random_particles(n, 9);
    ASSERT_EQ(p.size(), n);
    ASSERT_EQ(p.scalar.size(), n);
    const double spacing = 1 / std::cbrt(static_cast<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const Sphere& s = p.spheres[i];
      for (double c : {s.x, s.y, s.z}) {
        EXPECT_GE(c, 0);
        EXPECT_LT(c, 1);
      }
      EXPECT_GE(s.radius, 0.25 * spacing * (1 - 1e-15));
      EXPECT_LT(s.radius, 0.5 * spacing * (1 + 1e-15));
      EXPECT_EQ(p.scalar[i], s.z);
    }
  }
  EXPECT_EQ(random_particles(0, 1).size(), 0u);
}

TEST(Generators, LatticeLayout) {
  const Particles p = lattice_particles(2, 3, 4);
  ASSERT_EQ(p.size(), 24u);
  const double s = 0.25;
  for (std::size_t k = 0; k < 4; ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      for (std::size_t i = 0; i < 2; ++i) {
        const Sphere& sphere = p.spheres[i + 2 * (j + 3 * k)];
        EXPECT_EQ(sphere.x, (i + 0.5) * s);
        EXPECT_EQ(sphere.y, (j + 0.5) * s);
        EXPECT_EQ(sphere.z, (k + 0.5) * s);
        EXPECT_EQ(sphere.radius, 0.45 * s);
        EXPECT_EQ(p.scalar[i + 2 * (j + 3 * k)], sphere.z);
      }
    }
  }
}

TEST(Generators, SampleIsAFluidizedBedInItsCylinder) {
  const Particles p = sample_particles();
  ASSERT_EQ(p.size(), 40000u);
  ASSERT_EQ(p.scalar.size(), 40000u);
  EXPECT_EQ(p.spheres[0].x, -0x1.d1a176eeb4d16p-3);
  EXPECT_EQ(p.spheres[0].z, 0x1.4714f91a7034p-1);
  EXPECT_EQ(p.spheres[0].radius, 0x1.e84aa4d19566p-7);
  EXPECT_EQ(p.scalar[0], 0x1.26d490e812ea8p-2);
  std::size_t bottom = 0, top = 0;
  double bottom_speed = 0, top_speed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Sphere& s = p.spheres[i];
    EXPECT_LE(std::sqrt(s.x * s.x + s.y * s.y) + s.radius, 0.5 + 1e-12);
    EXPECT_GE(s.z - s.radius, 0);
    EXPECT_LE(s.z + s.radius, 1.6 + 1e-12);
    EXPECT_GE(s.radius, 0.010);
    EXPECT_LT(s.radius, 0.018);
    EXPECT_GE(p.scalar[i], 0);
    EXPECT_LE(p.scalar[i], 1);
    (s.z < 0.8 ? bottom : top) += 1;
    (s.z < 0.8 ? bottom_speed : top_speed) += p.scalar[i];
  }
  EXPECT_EQ(bottom, 34000u);
  EXPECT_EQ(top, 6000u);
  EXPECT_GT(top_speed / top, bottom_speed / bottom + 0.2);
  // The thrown-up particles thin out: (1 - 0.5)^4 of them, about 375, reach the upper half.
  const auto upper_plume =
      std::count_if(p.spheres.begin(), p.spheres.end(), [](const Sphere& s) { return s.z >= 1.2; });
  EXPECT_NEAR(static_cast<double>(upper_plume), 375, 75);
  expect_same(p, sample_particles());
}

TEST(Generators, RefuseTooManyParticles) {
  EXPECT_TRUE(throws_usage_error([] { random_particles(kMaxGeneratedParticles + 1, 1); },
                                 {"random:2147483648", "limit of 2147483647"}));
  EXPECT_TRUE(throws_usage_error([] { lattice_particles(2000, 2000, 2000); },
                                 {"lattice:2000,2000,2000", "limit"}));
  EXPECT_TRUE(throws_usage_error([] { lattice_particles(1, 0, 1); }, {"at least 1"}));
}

}  // namespace
}  // namespace vki::test
