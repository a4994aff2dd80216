// The binned reference (tests/reference/binned_ray_caster.hpp) must equal the brute-force ray
// caster bit for bit: same visible particle, depth, colour and clearance in every pixel. Scenes
// are small enough for brute force and pick the cases a pixel box can get wrong: spheres cut by
// the image border or the eye plane, behind the eye, containing it, far off axis under a wide
// field of view, exact ties, invalid spheres, and sub-pixel spheres between pixel centers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/generators.hpp"
#include "tests/reference/binned_ray_caster.hpp"
#include "tests/reference/ray_caster.hpp"
#include "tests/support/image_compare.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

// Returns the number of covered pixels, so a test can check its scene is not empty.
size_t expect_same_image(const Particles& particles, const FrameRequest& request) {
  ReferenceImage brute = reference_render(particles, request);
  ReferenceImage binned = binned_reference_render(particles, request);
  EXPECT_EQ(binned.width, brute.width);
  EXPECT_EQ(binned.height, brute.height);
  EXPECT_EQ(binned.ids, brute.ids);
  EXPECT_EQ(binned.depth, brute.depth);
  EXPECT_EQ(binned.rgba, brute.rgba);
  EXPECT_EQ(binned.clearance, brute.clearance);
  size_t covered = 0;
  for (int64_t id : brute.ids) covered += id >= 0;
  return covered;
}

TEST(BinnedReference, RandomSceneOddSizeScalarPhong) {
  Particles p = random_particles(500, 3);
  FrameRequest r = full_request(p, 67, 41);
  r.style.color_by = ColorBy::Scalar;
  EXPECT_GT(expect_same_image(p, r), 400u);
}

TEST(BinnedReference, SubPixelSpheresIdColoursLambert) {
  // 4000 spheres at 40x32: projected radii around a third of a pixel, many between centers.
  Particles p = random_particles(4000, 11);
  FrameRequest r = full_request(p, 40, 32, View::Front);
  r.style.color_by = ColorBy::Id;
  r.style.shading = Shading::Lambert;
  EXPECT_GT(expect_same_image(p, r), 200u);
}

TEST(BinnedReference, SampleSceneSlice) {
  Particles all = sample_particles();
  Particles p;
  for (size_t k = 0; k < all.size(); k += 10) {
    p.spheres.push_back(all.spheres[k]);
    p.scalar.push_back(all.scalar[k]);
  }
  FrameRequest r = full_request(p, 48, 64, View::Side);
  r.style.color_by = ColorBy::Scalar;
  EXPECT_GT(expect_same_image(p, r), 300u);
}

TEST(BinnedReference, EyeInsideTheCloudWideFieldOfView) {
  // Spheres straddling the eye plane, behind the eye, one containing the eye, and spheres close
  // to 80 degrees off axis.
  Particles p = random_particles(3000, 7);
  p.spheres.push_back({0.5, 0.5, 0.5, 0.01});  // contains the eye: never drawn
  FrameRequest r;
  r.width = 53;
  r.height = 37;
  r.camera = {{0.5, 0.5, 0.5}, {0.9, 0.6, 0.55}, {0, 0, 1}, 160};
  EXPECT_GT(expect_same_image(p, r), 1000u);
}

TEST(BinnedReference, ImageBorderTiesAndInvalidSpheres) {
  Particles p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.spheres = {{0.5, 0.5, 0.5, 0.3},   {0.5, 0.5, 0.5, 0.3},  // a tie: index 0 must stay
               {-0.2, 0.5, 0.5, 0.35}, {1.3, 1.1, 0.2, 0.4},  // cut by the image border
               {nan, 0.5, 0.5, 0.1},   {0.2, 0.2, 0.2, -1},  {0.8, 0.3, 0.6, 0}};
  FrameRequest r = full_request(p, 31, 29, View::Top);
  r.camera.fov_y_deg = 30;
  EXPECT_GT(expect_same_image(p, r), 100u);
}

TEST(BinnedReference, RefusesFastQuality) {
  Particles p = random_particles(10, 1);
  FrameRequest r = full_request(p, 8, 8);
  r.quality = Quality::Fast;
  EXPECT_THROW(binned_reference_render(p, r), UsageError);
}

}  // namespace
}  // namespace vki::test
