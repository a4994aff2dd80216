// Numerical behaviour at the extremes: scenes far from the origin (double and float32 input),
// tiny and huge spheres, spheres around and beside the eye, degenerate scenes, invalid values
// mixed in, extreme image sizes and repeatability. Each test compares with the double-precision
// reference ray caster or with a render that must be bit-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <string>
#include <vector>

#include "io/float32_precision.hpp"
#include "io/generators.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/reference/ray_caster.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

Frame render_and_compare(const std::string& name, const Particles& particles,
                         const FrameRequest& request) {
  Frame frame = ComputeRasterizer(context()).render(particles, request);
  expect_matches_reference(name, frame, particles, request);
  return frame;
}

double id_mismatch(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.ids.size(), b.ids.size());
  if (a.ids.size() != b.ids.size() || a.ids.empty()) return 1.0;
  size_t differ = 0;
  for (size_t i = 0; i < a.ids.size(); ++i) differ += a.ids[i] != b.ids[i];
  return double(differ) / double(a.ids.size());
}

size_t drawn_pixels(const Frame& f) {
  size_t n = 0;
  for (int64_t id : f.ids) n += id != -1;
  return n;
}

bool depth_bit_identical(const Frame& a, const Frame& b) {
  return a.depth.size() == b.depth.size() &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0;
}

Particles translated(const Particles& p, glm::dvec3 offset) {
  Particles q = p;
  for (Sphere& s : q.spheres) {
    s.x += offset.x;
    s.y += offset.y;
    s.z += offset.z;
  }
  return q;
}

// Eye on +z looking down -z at `target`, +y up, so the image's center ray is exactly -z.
FrameRequest axis_request(glm::dvec3 target, double distance, uint32_t w, uint32_t h,
                          double fov_y_deg = 40) {
  FrameRequest r;
  r.width = w;
  r.height = h;
  r.camera.eye = target + glm::dvec3(0, 0, distance);
  r.camera.target = target;
  r.camera.up = {0, 1, 0};
  r.camera.fov_y_deg = fov_y_deg;
  r.want_rgba = r.want_depth = r.want_ids = true;
  return r;
}

class ExtremesTest : public ValidatedTest {};

// --- 1. Far from the origin -------------------------------------------------------------------

TEST_F(ExtremesTest, FarFromTheOriginMatchesTheUntranslatedRender) {
  // Both renderers, and fast quality with a threshold that splats some of the spheres: the eye
  // rebase happens before either renderer or the splat rule sees a position.
  const uint32_t w = 128, h = 96;
  Particles p = random_particles(2000, 4);
  struct Mode {
    const char* name;
    Renderer renderer;
    double splat_below_px;  // 0: exact quality
  };
  for (Mode mode : {Mode{"compute", Renderer::Compute, 0}, Mode{"graphics", Renderer::Graphics, 0},
                    Mode{"fast", Renderer::Compute, 1.5}}) {
    RasterOptions options;
    options.renderer = mode.renderer;
    auto request_for = [&](const Particles& scene) {
      FrameRequest r = full_request(scene, w, h);
      if (mode.splat_below_px > 0) {
        r.quality = Quality::Fast;
        r.splat_below_px = mode.splat_below_px;
      }
      return r;
    };
    Frame base = ComputeRasterizer(context(), options).render(p, request_for(p));
    ASSERT_GT(drawn_pixels(base), base.ids.size() / 10) << mode.name;
    if (mode.splat_below_px > 0) {
      ASSERT_GT(base.counts.splats, 0u);
    }
    for (double t : {1e4, 1e6, 1e8}) {
      Particles q = translated(p, glm::dvec3(1.0, 0.93, 1.07) * t);
      FrameRequest r = request_for(q);
      Frame f = ComputeRasterizer(context(), options).render(q, r);
      char name[48];
      std::snprintf(name, sizeof name, "far_%s_%g", mode.name, t);
      if (mode.splat_below_px == 0) expect_matches_reference(name, f, q, r);
      EXPECT_EQ(f.counts.splats, base.counts.splats) << name;
      double mismatch = id_mismatch(f, base);
      std::printf("%s: id mismatch vs untranslated %.5f%%\n", name, 100 * mismatch);
      EXPECT_LT(mismatch, 1e-3) << name;
    }
  }
}

TEST_F(ExtremesTest, Float32InputFarFromTheOriginDegradationIsReported) {
  const uint32_t w = 128, h = 96;
  Particles p = random_particles(2000, 4);
  Frame base = ComputeRasterizer(context()).render(p, full_request(p, w, h));
  Particles q = translated(p, glm::dvec3(1.0, 0.93, 1.07) * 1e6);
  for (Sphere& s : q.spheres) {
    s.x = static_cast<float>(s.x);
    s.y = static_cast<float>(s.y);
    s.z = static_cast<float>(s.z);
    s.radius = static_cast<float>(s.radius);
  }
  q.input_was_float32 = true;
  Frame f = ComputeRasterizer(context()).render(q, full_request(q, w, h));
  double mismatch = id_mismatch(f, base);
  std::printf("float32 input at 1e6: id mismatch vs untranslated double render %.3f%%\n",
              100 * mismatch);
  RecordProperty("float32_1e6_id_mismatch_percent", std::to_string(100 * mismatch));
  // The tool tells the user (stderr and --json, test_cli.py): the rounding is flagged.
  std::optional<Float32Precision> precision = float32_precision(q);
  ASSERT_TRUE(precision.has_value());
  EXPECT_TRUE(precision->degraded()) << precision->step_per_radius();
  EXPECT_GT(mismatch, 0.001) << "float32 at 1e6 no longer degrades: revisit the warning's rule";
  EXPECT_GT(drawn_pixels(f), 0u) << "the float32 image is empty";
  for (int64_t id : f.ids)
    ASSERT_TRUE(id == -1 || (id >= 0 && id < int64_t(q.size()))) << "garbage id " << id;
  for (size_t i = 0; i < f.ids.size(); ++i)
    ASSERT_EQ(f.ids[i] == -1, std::isinf(f.depth[i])) << "depth/id disagree at pixel " << i;
}

// --- 2. Tiny and huge particles ---------------------------------------------------------------

TEST_F(ExtremesTest, TinySphereOnACenterRayCoversThatPixel) {
  // Odd size: the middle pixel's center ray is exactly the view axis, and the rebased center
  // (0, 0, -2.5) is exact in float32.
  const uint32_t w = 65, h = 65;
  Particles p;
  p.spheres.push_back({0.5, 0.5, 0.5, 1e-7});
  FrameRequest r = axis_request({0.5, 0.5, 0.5}, 2.5, w, h);
  Frame f = ComputeRasterizer(context()).render(p, r);
  ReferenceImage ref = reference_render(p, r);
  EXPECT_EQ(f.ids, ref.ids);
  size_t drawn = drawn_pixels(f);
  EXPECT_GE(drawn, 1u);
  EXPECT_LE(drawn, 4u);
  EXPECT_EQ(f.ids[(h / 2) * w + w / 2], 0);
  EXPECT_EQ(f.counts.in_view(), 1u);
  expect_matches_reference("tiny_on_ray", f, p, r);
}

TEST_F(ExtremesTest, TinySphereOffEveryCenterRayCoversNoPixel) {
  // Even size: the view axis passes through a pixel corner, 1/2 pixel (~0.014) from every center
  // ray at the sphere's distance, far more than the radius.
  const uint32_t w = 64, h = 64;
  Particles p;
  p.spheres.push_back({0.5, 0.5, 0.5, 1e-7});
  FrameRequest r = axis_request({0.5, 0.5, 0.5}, 2.5, w, h);
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(drawn_pixels(f), 0u);
  for (float d : f.depth) ASSERT_TRUE(std::isinf(d) && d > 0);
  EXPECT_EQ(f.counts.input, 1u);
  EXPECT_EQ(f.counts.skipped, 0u);
  EXPECT_EQ(f.counts.culled, 1u) << "a sphere covering no pixel center counts as culled";
  EXPECT_EQ(f.counts.in_view(), 0u);
  EXPECT_EQ(f.ids, reference_render(p, r).ids);
}

TEST_F(ExtremesTest, SphereLargerThanTheViewFillsTheImage) {
  // Angular radius asin(10/20) = 30 degrees > the 27.2 degree half diagonal of a square 40 degree
  // view.
  const uint32_t w = 64, h = 64;
  Particles p;
  p.spheres.push_back({3, -2, 1, 10});
  FrameRequest r = axis_request({3, -2, 1}, 20, w, h);
  Frame f = render_and_compare("huge_sphere", p, r);
  for (int64_t id : f.ids) ASSERT_EQ(id, 0);
  for (uint32_t c : f.rgba) ASSERT_NE(c, r.style.background_rgba);
  for (float d : f.depth) ASSERT_TRUE(std::isfinite(d) && d >= 10.0f && d < 20.0f) << d;
}

TEST_F(ExtremesTest, SphereContainingTheEyeIsNotDrawn) {
  const uint32_t w = 64, h = 48;
  Particles p;
  FrameRequest r = axis_request({0, 0, 0}, 3, w, h);
  p.spheres.push_back({0.05, -0.02, 3.01, 0.5});  // contains the eye at (0, 0, 3)
  Frame alone = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(drawn_pixels(alone), 0u);
  for (float d : alone.depth) ASSERT_TRUE(std::isinf(d) && d > 0) << d;
  for (uint32_t c : alone.rgba) ASSERT_EQ(c, r.style.background_rgba);
  EXPECT_EQ(alone.counts.culled, 1u);

  p.spheres.push_back({0.2, 0.1, 0, 0.3});  // in view, behind the eye's sphere surface
  Frame f = render_and_compare("eye_inside", p, r);
  EXPECT_GT(drawn_pixels(f), 0u);
  for (size_t i = 0; i < f.ids.size(); ++i) {
    ASSERT_NE(f.ids[i], 0) << "the sphere around the eye is drawn at pixel " << i;
    ASSERT_FALSE(std::isnan(f.depth[i])) << i;
    if (f.ids[i] == -1) {
      ASSERT_TRUE(std::isinf(f.depth[i]) && f.depth[i] > 0) << i;
    }
  }
  EXPECT_EQ(f.counts.culled, 1u);
  EXPECT_EQ(f.counts.in_view(), 1u);
}

TEST_F(ExtremesTest, SpheresCrossingTheEyePlaneMatchReference) {
  // Eye at the origin looking down -z with a wide view. Each sphere's center lies 0.1 in front of
  // (or behind) the eye plane and beside the eye, with a radius larger than that forward distance
  // but smaller than the distance to the eye.
  const uint32_t w = 120, h = 90;
  FrameRequest r = axis_request({0, 0, -1}, 1, w, h, 100);
  Particles p;
  p.spheres.push_back({0.5, 0.0, -0.1, 0.3});
  p.spheres.push_back({-0.4, 0.3, -0.05, 0.45});
  p.spheres.push_back({0.0, -0.5, 0.1, 0.45});  // center behind the eye plane
  p.spheres.push_back({-0.3, -0.3, -0.2, 0.35});
  p.spheres.push_back({0.0, 0.0, -3.0, 0.8});  // a normal sphere behind them
  for (const Sphere& s : p.spheres)
    ASSERT_GT(std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z), s.radius);
  Frame f = render_and_compare("eye_plane", p, r);
  EXPECT_EQ(f.counts.culled, 0u);
  for (int64_t i = 0; i < 4; ++i)
    EXPECT_NE(std::find(f.ids.begin(), f.ids.end(), i), f.ids.end()) << "sphere " << i;
}

// --- 3. Degenerate scenes ---------------------------------------------------------------------

TEST_F(ExtremesTest, EmptySceneIsBackground) {
  Particles p;
  FrameRequest r = full_request(p, 33, 17);
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(f.counts.input, 0u);
  EXPECT_EQ(f.counts.in_view(), 0u);
  for (uint32_t c : f.rgba) ASSERT_EQ(c, r.style.background_rgba);
  for (int64_t id : f.ids) ASSERT_EQ(id, -1);
  for (float d : f.depth) ASSERT_TRUE(std::isinf(d) && d > 0);
}

TEST_F(ExtremesTest, OneParticleMatchesReference) {
  Particles p;
  p.spheres.push_back({0.3, 0.6, 0.2, 0.1});
  FrameRequest r = full_request(p, 80, 60);
  Frame f = render_and_compare("one_particle", p, r);
  EXPECT_GT(drawn_pixels(f), 100u);
  EXPECT_EQ(f.counts.in_view(), 1u);
}

TEST_F(ExtremesTest, CoincidentParticlesAreDeterministicAndTheSmallestIndexWins) {
  Particles p;
  p.spheres.assign(1000, Sphere{0.4, 0.5, 0.6, 0.2});
  FrameRequest r = full_request(p, 64, 64);
  r.style.color_by = ColorBy::Id;
  ComputeRasterizer rasterizer(context());
  Frame a = rasterizer.render(p, r);
  Frame b = rasterizer.render(p, r);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_TRUE(depth_bit_identical(a, b));
  EXPECT_GT(drawn_pixels(a), 100u);
  for (int64_t id : a.ids) ASSERT_TRUE(id == -1 || id == 0) << id;
  expect_matches_reference("coincident", a, p, r);
}

TEST_F(ExtremesTest, EverythingBehindTheCameraIsCulled) {
  Particles p = random_particles(500, 6);
  p.scalar.clear();
  FrameRequest r = axis_request({0.5, 0.5, -1}, 1, 64, 64);  // eye at z = 0, cloud at z >= 0
  for (Sphere& s : p.spheres) s.z += 2 * s.radius;           // strictly behind the eye plane
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(f.counts.culled, p.size());
  EXPECT_EQ(f.counts.in_view(), 0u);
  for (uint32_t c : f.rgba) ASSERT_EQ(c, r.style.background_rgba);
  for (int64_t id : f.ids) ASSERT_EQ(id, -1);
  for (float d : f.depth) ASSERT_TRUE(std::isinf(d) && d > 0);
}

TEST_F(ExtremesTest, SpheresBesideTheViewAreCulled) {
  // In front of the eye, but past the left, right, top and bottom edges of a 40 degree view at
  // distance 1 (tan 20 deg = 0.364, 0.364 * 4/3 across): culled and counted, before any pixel.
  Particles p;
  const double sides[5][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {1, 1}};
  for (const auto& side : sides)
    p.spheres.push_back({0.5 + 0.6 * side[0], 0.5 + 0.6 * side[1], -0.5, 0.05});
  p.spheres.push_back({0.5, 0.5, -0.5, 0.05});  // the one in view
  FrameRequest r = axis_request({0.5, 0.5, -0.5}, 1, 64, 48);
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(f.counts.culled, 5u);
  EXPECT_EQ(f.counts.in_view(), 1u);
  for (int64_t id : f.ids) ASSERT_TRUE(id == -1 || id == 5) << id;
  expect_matches_reference("beside_the_view", f, p, r);
}

// --- 4. Bad values mixed in -------------------------------------------------------------------

TEST_F(ExtremesTest, InvalidValuesAreSkippedAndLeaveTheImageUnchanged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Particles clean = random_particles(400, 12);
  clean.scalar.clear();
  // The invalid particles go in between the valid ones, so ids shift: map them back.
  Particles dirty;
  std::vector<int64_t> clean_index;  // dirty index -> clean index, -1 for an invalid one
  const Sphere bad[] = {{nan, 0.5, 0.5, 0.1}, {0.5, inf, 0.5, 0.1},  {0.5, 0.5, -inf, 0.1},
                        {0.5, 0.5, 0.5, 0.0}, {0.5, 0.5, 0.5, -0.2}, {0.5, 0.5, 0.5, nan},
                        {0.5, 0.5, 0.5, inf}, {0.5, 0.5, 0.5, -inf}, {nan, nan, nan, nan},
                        {0.5, 0.5, 0.5, -0.0}};
  const size_t n_bad = sizeof bad / sizeof bad[0];
  for (size_t i = 0; i < clean.size(); ++i) {
    if (i % 40 == 0 && i / 40 < n_bad) {
      dirty.spheres.push_back(bad[i / 40]);
      clean_index.push_back(-1);
    }
    dirty.spheres.push_back(clean.spheres[i]);
    clean_index.push_back(int64_t(i));
  }
  ASSERT_EQ(dirty.size(), clean.size() + n_bad);
  // global_index keeps the clean ids, so the ID images must be equal as they are.
  for (int64_t c : clean_index) dirty.global_index.push_back(c < 0 ? 0xfffffffeu : uint32_t(c));

  FrameRequest r = full_request(clean, 96, 72);
  ComputeRasterizer rasterizer(context());
  Frame before = rasterizer.render(clean, r);
  Frame after = rasterizer.render(dirty, r);
  EXPECT_EQ(after.counts.input, dirty.size());
  EXPECT_EQ(after.counts.skipped, n_bad);
  EXPECT_EQ(after.counts.culled, before.counts.culled);
  EXPECT_EQ(after.counts.in_view(), before.counts.in_view());
  EXPECT_EQ(before.rgba, after.rgba);
  EXPECT_EQ(before.ids, after.ids);
  EXPECT_TRUE(depth_bit_identical(before, after));

  // Without global_index the ids are positions in the dirty set; they map back one to one.
  dirty.global_index.clear();
  Frame plain = rasterizer.render(dirty, r);
  EXPECT_EQ(plain.counts.skipped, n_bad);
  EXPECT_EQ(before.rgba, plain.rgba);
  EXPECT_TRUE(depth_bit_identical(before, plain));
  ASSERT_EQ(plain.ids.size(), before.ids.size());
  for (size_t i = 0; i < plain.ids.size(); ++i)
    ASSERT_EQ(plain.ids[i] < 0 ? -1 : clean_index[plain.ids[i]], before.ids[i]) << i;
  EXPECT_GT(drawn_pixels(before), 0u);
}

// --- 5. Image sizes ---------------------------------------------------------------------------

TEST_F(ExtremesTest, TinyImagesMatchReference) {
  struct Size {
    uint32_t w, h;
  };
  for (Size s : {Size{1, 1}, Size{2, 1}, Size{1, 2}, Size{3, 1}, Size{1, 3}}) {
    for (uint64_t seed : {1, 2, 3}) {
      Particles p = random_particles(300, seed);
      FrameRequest r = full_request(p, s.w, s.h, seed == 2 ? View::Front : View::Iso);
      r.style.color_by = ColorBy::Scalar;
      Frame f = ComputeRasterizer(context()).render(p, r);
      ASSERT_EQ(f.ids.size(), size_t{s.w} * s.h);
      ASSERT_EQ(f.rgba.size(), size_t{s.w} * s.h);
      ASSERT_EQ(f.depth.size(), size_t{s.w} * s.h);
      ReferenceImage ref = reference_render(p, r);
      std::string name =
          "size_" + std::to_string(s.w) + "x" + std::to_string(s.h) + "_" + std::to_string(seed);
      EXPECT_EQ(f.ids, ref.ids) << name;  // < 0.1% of at most 3 pixels: exact
      expect_matches_reference(name, f, p, r);
    }
  }
}

TEST_F(ExtremesTest, LongestImagesMatchReference) {
  // The CLI's largest dimension (65536, util/parse.cpp) along one axis, one or two pixels along
  // the other: a row of 200 spheres along the long axis, seen with the field of view that spans
  // it (a vertical one of 0.001 degrees for the wide images), so that every pixel row is a ray
  // fan a few 10^-5 of the scene high.
  struct Size {
    uint32_t w, h;
  };
  for (Size s : {Size{65536, 1}, Size{1, 65536}, Size{65536, 2}}) {
    const bool wide = s.w > s.h;
    Particles p;
    for (int i = 0; i < 200; ++i) {
      const double along = (i + 0.5) / 200;
      p.spheres.push_back({wide ? along : 0.5, wide ? 0.5 : along, 0.5, 0.003});
    }
    const double tan_y = wide ? 0.6 * s.h / s.w : 0.6;
    FrameRequest r =
        axis_request({0.5, 0.5, 0.5}, 1, s.w, s.h, 2 * std::atan(tan_y) * 180 / std::acos(-1.0));
    Frame f = ComputeRasterizer(context()).render(p, r);
    std::string name = "size_" + std::to_string(s.w) + "x" + std::to_string(s.h);
    ASSERT_EQ(f.ids.size(), size_t{s.w} * s.h) << name;
    EXPECT_GT(drawn_pixels(f), f.ids.size() / 2) << name;  // 200 spheres of ~330 pixels each
    expect_matches_reference(name, f, p, r);               // IDs differ in < 0.1% of the pixels
  }
}

TEST_F(ExtremesTest, OddLargeImageMatchesReference) {
  // Large spheres in many pixels: seed 21 has pixel center rays that graze a silhouette, where
  // the looser grazing tolerance of expect_matches_reference applies (measured 1.4e-5).
  Particles p = random_particles(40, 21);
  FrameRequest r = full_request(p, 1023, 767);
  r.style.color_by = ColorBy::Scalar;
  Frame f = render_and_compare("size_1023x767", p, r);
  EXPECT_GT(drawn_pixels(f), 10000u);
}

TEST_F(ExtremesTest, TooLargeImageIsRefusedWithTheLimit) {
  Particles p = random_particles(10, 1);
  ComputeRasterizer rasterizer(context());
  FrameRequest r = full_request(p, 65536, 65536);
  try {
    rasterizer.render(p, r);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(rasterizer.max_pixels())),
              std::string::npos)
        << e.what();
  }
  // The rasterizer stays usable after the refusal.
  Frame f = rasterizer.render(p, full_request(p, 16, 16));
  EXPECT_EQ(f.ids.size(), 256u);
}

// --- 6. Determinism ---------------------------------------------------------------------------

TEST_F(ExtremesTest, RepeatedRendersAreBitIdentical) {
  Particles p = random_particles(20000, 8);
  FrameRequest r = full_request(p, 200, 150);
  r.style.color_by = ColorBy::Scalar;
  ComputeRasterizer rasterizer(context());
  Frame first = rasterizer.render(p, r);
  EXPECT_GT(drawn_pixels(first), first.ids.size() / 4);
  for (int run = 1; run < 3; ++run) {
    Frame again = run == 1 ? rasterizer.render(p, r) : ComputeRasterizer(context()).render(p, r);
    EXPECT_EQ(first.rgba, again.rgba) << "run " << run;
    EXPECT_EQ(first.ids, again.ids) << "run " << run;
    EXPECT_TRUE(depth_bit_identical(first, again)) << "run " << run;
  }
}

}  // namespace
}  // namespace vki::test
