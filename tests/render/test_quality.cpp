// Fast quality (style.hpp, Quality::Fast): sub-pixel spheres become one-pixel splats. Checked
// against the reference ray caster's model of the same rule, and against exact rendering where
// no sphere is small enough to splat.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/generators.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/reference/ray_caster.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

class QualityTest : public ValidatedTest {};

FrameRequest fast(FrameRequest r, double splat_below_px) {
  r.quality = Quality::Fast;
  r.splat_below_px = splat_below_px;
  return r;
}

TEST_F(QualityTest, TinySphereBetweenCenterRaysBecomesOneSplatPixel) {
  // Even size: the sphere projects onto the corner of the four middle pixels and no center ray
  // hits it (exact draws nothing); fast draws exactly one pixel at its center distance.
  const uint32_t w = 64, h = 64;
  Particles p;
  p.spheres.push_back({0.5, 0.5, 0.5, 1e-7});
  FrameRequest r;
  r.width = w;
  r.height = h;
  r.camera = {{0.5, 0.5, 3.0}, {0.5, 0.5, 0.5}, {0, 1, 0}, 40};
  r.want_rgba = r.want_depth = r.want_ids = true;
  Frame f = ComputeRasterizer(context()).render(p, fast(r, 0.25));
  size_t drawn = 0;
  for (size_t i = 0; i < f.ids.size(); ++i) {
    if (f.ids[i] == -1) continue;
    ++drawn;
    EXPECT_EQ(f.ids[i], 0);
    EXPECT_NEAR(f.depth[i], 2.5, 2.5e-6);
  }
  EXPECT_EQ(drawn, 1u);
  EXPECT_EQ(f.counts.splats, 1u);
  EXPECT_EQ(f.counts.in_view(), 1u);
  EXPECT_EQ(f.ids, reference_render(p, fast(r, 0.25)).ids);
}

TEST_F(QualityTest, FastEqualsExactWhenNoSphereIsBelowTheThreshold) {
  Particles p = lattice_particles(6, 5, 4);
  FrameRequest exact = full_request(p, 101, 77, View::Iso);
  ComputeRasterizer rasterizer(context());
  Frame a = rasterizer.render(p, exact);
  Frame b = rasterizer.render(p, fast(exact, 0.25));
  EXPECT_EQ(b.counts.splats, 0u);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(0, std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)));
}

TEST_F(QualityTest, MixedSplatsAndSpheresMatchTheReferenceModel) {
  // 3000 random spheres at 96x80 have projected radii around 0.7-2 pixels: a threshold of 1.2
  // splits them into splats and ray-cast spheres.
  Particles p = random_particles(3000, 5);
  FrameRequest r = fast(full_request(p, 96, 80, View::Iso), 1.2);
  r.style.color_by = ColorBy::Scalar;
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_GT(f.counts.splats, 100u);
  EXPECT_LT(f.counts.splats, f.counts.in_view());
  expect_matches_reference("fast_mixed", f, p, r);
}

TEST_F(QualityTest, EverySphereSplattedMatchesTheReferenceModel) {
  Particles p = random_particles(2000, 9);
  FrameRequest r = fast(full_request(p, 128, 128, View::Front), 1e9);
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(f.counts.splats, f.counts.in_view());
  EXPECT_EQ(f.counts.large, 0u);
  expect_matches_reference("fast_all_splats", f, p, r);
}

TEST_F(QualityTest, DefaultThresholdIsAQuarterPixel) {
  // One sphere at the view's center, 2.5 in front of the eye, 64 pixels over a 40 degree field:
  // 64 / (2 * 2.5 * tan 20 deg) = 35.2 pixels a unit, so these radii project to 0.2 and 0.3 px.
  const double pixels_a_unit = 64 / (2 * 2.5 * std::tan(20 * std::acos(-1.0) / 180));
  for (double projected : {0.2, 0.3}) {
    Particles p;
    p.spheres.push_back({0.5, 0.5, 0.5, projected / pixels_a_unit});
    FrameRequest r;
    r.width = r.height = 64;
    r.camera = {{0.5, 0.5, 3.0}, {0.5, 0.5, 0.5}, {0, 1, 0}, 40};
    r.want_ids = true;
    r.quality = Quality::Fast;  // splat_below_px left at its default
    Frame f = ComputeRasterizer(context()).render(p, r);
    EXPECT_EQ(f.counts.splats, projected < 0.25 ? 1u : 0u) << projected << " px";
  }
}

TEST_F(QualityTest, FastQualityIsDeterministic) {
  Particles p = random_particles(20000, 8);
  FrameRequest r = fast(full_request(p, 200, 150), 2);
  Frame a = ComputeRasterizer(context()).render(p, r);
  Frame b = ComputeRasterizer(context()).render(p, r);
  EXPECT_GT(a.counts.splats, 0u);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
}

TEST_F(QualityTest, SpheresCrossingTheEyePlaneAreNeverSplats) {
  // The rule splats only spheres entirely in front of the eye (z > r): where z <= r the
  // projected radius r / z is meaningless (negative behind the plane), so with a threshold no
  // other sphere escapes, these four are still ray cast exactly, as in exact quality.
  FrameRequest r;
  r.width = 120;
  r.height = 90;
  r.camera = {{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 100};
  r.want_rgba = r.want_depth = r.want_ids = true;
  Particles p;
  p.spheres.push_back({0.5, 0.0, -0.1, 0.3});
  p.spheres.push_back({-0.4, 0.3, -0.05, 0.45});
  p.spheres.push_back({0.0, -0.5, 0.1, 0.45});  // center behind the eye plane
  p.spheres.push_back({-0.3, -0.3, -0.2, 0.35});
  Frame exact = ComputeRasterizer(context()).render(p, r);
  Frame f = ComputeRasterizer(context()).render(p, fast(r, 1e6));
  EXPECT_EQ(f.counts.splats, 0u);
  EXPECT_EQ(f.counts.in_view(), 4u);
  EXPECT_EQ(f.ids, exact.ids);
  EXPECT_EQ(f.rgba, exact.rgba);
}

TEST_F(QualityTest, BadThresholdIsRefused) {
  Particles p = lattice_particles(2, 2, 2);
  for (double bad : {-1.0, std::nan(""), double(INFINITY)}) {
    FrameRequest r = fast(full_request(p, 16, 16), bad);
    EXPECT_THROW(ComputeRasterizer(context()).render(p, r), UsageError) << bad;
  }
  EXPECT_THROW(parse_quality("medium"), UsageError);
}

}  // namespace
}  // namespace vki::test
