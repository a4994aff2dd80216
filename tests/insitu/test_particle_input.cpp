// read_particles against the values it was given, for every layout and type, at a size where
// the read runs on several threads in blocks of 4096 (the last one partial): a particle read
// from its neighbour's entry, or left out at a block's edge, changes too little of an image to
// be caught by the image tests of test_c_api, but not one field escapes this.
#include <gtest/gtest.h>

#include <vector>

#include "insitu/particle_input.hpp"

namespace vki::insitu {
namespace {

constexpr uint64_t kCount = 140000;

// Particle i: every value distinct and exact in float32.
Sphere expected_sphere(uint64_t i, double constant_radius = 0) {
  return {double(i), 2.0 * i + 1, 3.0 * i + 2,
          constant_radius > 0 ? constant_radius : 1 + double(i % 7)};
}
double expected_scalar(uint64_t i) { return 0.5 * double(i); }

void expect_read(const Particles& out, bool with_scalar, double constant_radius = 0) {
  ASSERT_EQ(out.size(), kCount);
  ASSERT_EQ(out.scalar.size(), with_scalar ? kCount : 0);
  for (uint64_t i = 0; i < kCount; ++i) {
    const Sphere e = expected_sphere(i, constant_radius), &s = out.spheres[i];
    ASSERT_TRUE(s.x == e.x && s.y == e.y && s.z == e.z && s.radius == e.radius)
        << "particle " << i << " reads (" << s.x << ", " << s.y << ", " << s.z << ", " << s.radius
        << ")";
    if (with_scalar) {
      ASSERT_EQ(out.scalar[i], expected_scalar(i)) << "scalar " << i;
    }
  }
}

TEST(ParticleInput, EveryLayoutAndTypeReadsEveryParticle) {
  std::vector<float> aos(kCount * 5);   // x y z r s per particle, float32
  std::vector<double> soa(kCount * 5);  // x[], y[], z[], r[], s[], float64
  for (uint64_t i = 0; i < kCount; ++i) {
    const Sphere e = expected_sphere(i);
    const double v[5] = {e.x, e.y, e.z, e.radius, expected_scalar(i)};
    for (int c = 0; c < 5; ++c) aos[i * 5 + c] = float(v[c]), soa[c * kCount + i] = v[c];
  }
  const size_t stride = 5 * sizeof(float);
  vki_particle_arrays a{};
  a.count = kCount;
  a.xyz = {aos.data(), VKI_FLOAT32, stride};
  a.radius = {aos.data() + 3, VKI_FLOAT32, stride};
  a.scalar = {aos.data() + 4, VKI_FLOAT32, stride};
  vki_particle_arrays s{};
  s.count = kCount;
  s.x = {soa.data(), VKI_FLOAT64, 0};
  s.y = {soa.data() + kCount, VKI_FLOAT64, 0};
  s.z = {soa.data() + 2 * kCount, VKI_FLOAT64, sizeof(double)};
  s.radius = {soa.data() + 3 * kCount, VKI_FLOAT64, 0};
  s.scalar = {soa.data() + 4 * kCount, VKI_FLOAT64, 0};
  vki_particle_arrays constant = s;  // no radius array and no scalar
  constant.radius = {};
  constant.constant_radius = 0.25;
  constant.scalar = {};

  Particles out;  // one, reused from read to read as a session reuses it from frame to frame
  for (const vki_particle_arrays* arrays : {&a, &s, &constant, &a}) {
    check_arrays(*arrays);
    read_particles(*arrays, out);
    const bool with_scalar = arrays != &constant;
    expect_read(out, with_scalar, arrays == &constant ? 0.25 : 0);
    EXPECT_EQ(out.input_was_float32, arrays == &a);
  }
}

}  // namespace
}  // namespace vki::insitu
