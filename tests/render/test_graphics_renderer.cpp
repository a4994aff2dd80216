// The graphics renderer (vertex-pulled quads, fragment ray casting) against the compute renderer
// and the reference ray caster. Both renderers test the same pixel centers with the same
// formulas, so on one device their key images should be the same bits: IDs and colours
// identical, depths within 1e-6 relative (the tolerance), and the number of depths that
// are not bit-identical printed (0 expected on lavapipe).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "io/generators.hpp"
#include "render/compute_rasterizer.hpp"
#include "shaders/common/sphere_quads.glsl"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

Frame render_with(Renderer renderer, const Particles& p, const FrameRequest& r,
                  uint64_t chunk_particles = 0) {
  RasterOptions options;
  options.renderer = renderer;
  options.chunk_particles = chunk_particles;
  return ComputeRasterizer(context(), options).render(p, r);
}

// Renders with both renderers (the graphics one from buffers of `graphics_chunk` particles, 0:
// one buffer) and expects the same image; returns the graphics frame.
Frame expect_same_as_compute(const std::string& name, const Particles& p, const FrameRequest& r,
                             uint64_t graphics_chunk = 0) {
  Frame compute = render_with(Renderer::Compute, p, r);
  Frame graphics = render_with(Renderer::Graphics, p, r, graphics_chunk);
  EXPECT_EQ(graphics.ids, compute.ids) << name;
  EXPECT_EQ(graphics.rgba, compute.rgba) << name;
  EXPECT_EQ(graphics.counts.skipped, compute.counts.skipped) << name;
  EXPECT_EQ(graphics.counts.culled, compute.counts.culled) << name;
  EXPECT_EQ(graphics.counts.splats, compute.counts.splats) << name;
  EXPECT_EQ(graphics.depth.size(), compute.depth.size()) << name;
  size_t not_bit_identical = 0, covered = 0;
  double worst = 0;
  for (size_t i = 0; i < std::min(graphics.depth.size(), compute.depth.size()); ++i) {
    float g = graphics.depth[i], c = compute.depth[i];
    if (std::isinf(c)) {
      EXPECT_TRUE(std::isinf(g)) << name << " pixel " << i;
      continue;
    }
    ++covered;
    if (std::memcmp(&g, &c, sizeof g) != 0) ++not_bit_identical;
    worst = std::max(worst, std::abs(double(g) - double(c)) / double(c));
  }
  EXPECT_LE(worst, 1e-6) << name;
  std::printf("%s: %zu covered pixels, %zu depths not bit-identical, max relative %.3g\n",
              name.c_str(), covered, not_bit_identical, worst);
  return graphics;
}

class GraphicsRendererTest : public ValidatedTest {
 protected:
  void SetUp() override {
    ValidatedTest::SetUp();
    if (!context().graphics_renderer_supported())
      GTEST_SKIP() << context().info().name << " lacks dynamic rendering or shader atomics";
  }
};

// Chunked uploads (ComputeRasterizerTest.ChunkedUploadGivesTheSameImage) through the graphics
// pipeline: one draw sequence per chunk into the same keys, IDs offset by the chunk's first.
TEST_F(GraphicsRendererTest, ChunkedUploadMatchesTheComputeRenderer) {
  Particles p = random_particles(10007, 9);
  FrameRequest r = full_request(p, 120, 90, View::Iso);
  r.want_depth = r.want_ids = true;
  expect_same_as_compute("chunked", p, r, 1000);
  for (uint32_t i = 0; i < p.size(); ++i) p.global_index.push_back(3 * i + 1);
  expect_same_as_compute("chunked_global_ids", p, r, 1000);
}

// Deferred shading behind the fragment stage: index keys from the fragments, then shade.comp,
// give the same image as fragments that shade, for exact and fast quality, chunks and global IDs.
TEST_F(GraphicsRendererTest, DeferredShadingGivesTheSameImage) {
  Particles p = random_particles(8009, 17);
  p.spheres[5].radius = -1;
  for (uint32_t i = 0; i < p.size(); ++i) p.global_index.push_back(3 * i + 2);
  FrameRequest r = full_request(p, 131, 97, View::Iso);
  r.want_depth = r.want_ids = true;
  r.style.color_by = ColorBy::Id;
  r.splat_below_px = 1.5;
  for (Quality quality : {Quality::Exact, Quality::Fast}) {
    r.quality = quality;
    RasterOptions in_pass{.renderer = Renderer::Graphics,
                          .deferred_shading = DeferredShading::Off,
                          .chunk_particles = 3000};
    RasterOptions deferred = in_pass;
    deferred.deferred_shading = DeferredShading::On;
    Frame a = ComputeRasterizer(context(), in_pass).render(p, r);
    Frame b = ComputeRasterizer(context(), deferred).render(p, r);
    EXPECT_FALSE(a.deferred_shading);
    EXPECT_TRUE(b.deferred_shading);
    EXPECT_EQ(a.rgba, b.rgba) << int(quality);
    EXPECT_EQ(a.depth, b.depth) << int(quality);
    EXPECT_EQ(a.ids, b.ids) << int(quality);
    EXPECT_EQ(a.counts.skipped, 1u);
    EXPECT_EQ(b.counts.splats, a.counts.splats);
  }
}

TEST(DepthOfDistance, KeepsTheOrderOfDistancesInsideTheDepthRange) {
  float previous = glsl::depth_of_distance(0.0f);
  EXPECT_GT(previous, 0.0f);
  for (float t : {1e-30f, 1e-6f, 0.5f, 1.0f, 1.0000001f, 3.0f, 1e6f, 1e30f, 3.4e38f}) {
    float d = glsl::depth_of_distance(t);
    EXPECT_GE(d, previous) << t;
    EXPECT_LT(d, 1.0f) << t;
    previous = d;
  }
  // Distances 4 ulp apart stay distinct (the mapping drops two bits).
  EXPECT_LT(glsl::depth_of_distance(1.0f),
            glsl::depth_of_distance(std::bit_cast<float>(std::bit_cast<uint32_t>(1.0f) + 4)));
}

TEST_F(GraphicsRendererTest, RandomScenesMatchTheComputeRenderer) {
  struct Case {
    uint64_t n, seed;
    uint32_t w, h;
    View view;
  };
  for (Case k : {Case{2000, 1, 97, 61, View::Iso}, Case{3000, 7, 128, 128, View::Front},
                 Case{500, 42, 200, 90, View::Top}, Case{1500, 3, 61, 97, View::Side},
                 Case{20000, 5, 257, 255, View::Iso}, Case{40, 2, 1, 1, View::Iso}}) {
    Particles p = random_particles(k.n, k.seed);
    FrameRequest r = full_request(p, k.w, k.h, k.view);
    r.style.color_by = ColorBy::Scalar;
    expect_same_as_compute(
        "random_" + std::to_string(k.n) + "_" + std::to_string(k.w) + "x" + std::to_string(k.h), p,
        r);
  }
}

TEST_F(GraphicsRendererTest, LargeFootprintsMatchTheComputeRenderer) {
  Particles p = lattice_particles(6, 5, 4);
  p.spheres.push_back({0.5, 0.5, 0.5, 0.3});  // one sphere covering much of the image
  p.spheres.push_back({0.1, 0.9, 0.2, 2.0});  // one bigger than the view
  p.scalar.resize(p.spheres.size(), 0.5);
  FrameRequest r = full_request(p, 101, 77, View::Iso);
  r.style.shading = Shading::Lambert;
  expect_same_as_compute("lattice_large", p, r);
}

TEST_F(GraphicsRendererTest, EyeInsideTheCloudMatchesComputeAndReference) {
  // Spheres behind the eye, crossing the eye plane and containing the eye.
  Particles p = random_particles(800, 11);
  FrameRequest r = full_request(p, 120, 80, View::Iso);
  r.camera.eye = {0.5, 0.45, 0.52};
  r.camera.target = {0.9, 0.9, 0.6};
  r.camera.fov_y_deg = 75;
  r.style.color_by = ColorBy::Id;
  Frame f = expect_same_as_compute("close_camera", p, r);
  EXPECT_GT(f.counts.culled, 0u);
  expect_matches_reference("graphics_close_camera", f, p, r);
}

TEST_F(GraphicsRendererTest, RandomScenesMatchTheReference) {
  for (uint64_t seed : {1u, 9u}) {
    Particles p = random_particles(3000, seed);
    FrameRequest r = full_request(p, 131, 89, View::Iso);
    r.style.color_by = ColorBy::Scalar;
    expect_matches_reference("graphics_random_" + std::to_string(seed),
                             render_with(Renderer::Graphics, p, r), p, r);
  }
}

TEST_F(GraphicsRendererTest, FastQualitySplatsMatchTheComputeRenderer) {
  Particles p = random_particles(20000, 4);
  for (auto& s : p.spheres) s.radius *= 0.05;  // most are sub-pixel
  FrameRequest r = full_request(p, 160, 120, View::Iso);
  r.quality = Quality::Fast;
  r.splat_below_px = 0.5;
  Frame f = expect_same_as_compute("splats", p, r);
  EXPECT_GT(f.counts.splats, 0u);
}

TEST_F(GraphicsRendererTest, EmptySceneIsBackground) {
  Particles p;
  FrameRequest r = full_request(p, 16, 9, View::Iso);
  r.style.background_rgba = 0xff010203u;
  Frame f = render_with(Renderer::Graphics, p, r);
  EXPECT_EQ(f.counts.input, 0u);
  for (uint32_t v : f.rgba) ASSERT_EQ(v, 0xff010203u);
  for (int64_t id : f.ids) ASSERT_EQ(id, -1);
  for (float d : f.depth) ASSERT_TRUE(std::isinf(d));
}

TEST_F(GraphicsRendererTest, RepeatedRendersAreBitIdentical) {
  // Coincident spheres too: their depth ties are broken by the key's payload, not by the order
  // in which fragments arrive.
  Particles p = random_particles(5000, 12);
  for (int i = 0; i < 50; ++i) p.spheres[i] = p.spheres[0];
  FrameRequest r = full_request(p, 96, 64, View::Iso);
  Frame a = render_with(Renderer::Graphics, p, r);
  Frame b = render_with(Renderer::Graphics, p, r);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
}

TEST_F(GraphicsRendererTest, InvalidParticlesAreSkippedAndCounted) {
  Particles p = random_particles(300, 5);
  FrameRequest r = full_request(p, 64, 64, View::Iso);
  Frame before = render_with(Renderer::Graphics, p, r);
  const double nan = std::nan("");
  p.spheres.push_back({nan, 0.5, 0.5, 0.1});
  p.spheres.push_back({0.5, INFINITY, 0.5, 0.1});
  p.spheres.push_back({0.5, 0.5, 0.5, 0.0});
  p.spheres.push_back({0.5, 0.5, 0.5, -1.0});
  p.spheres.push_back({0.5, 0.5, 0.5, nan});
  p.scalar.resize(p.spheres.size(), 0.5);
  Frame after = expect_same_as_compute("invalid", p, r);
  EXPECT_EQ(after.counts.skipped, 5u);
  EXPECT_EQ(after.counts.input, 305u);
  EXPECT_EQ(before.rgba, after.rgba);
  EXPECT_EQ(before.ids, after.ids);
}

TEST_F(GraphicsRendererTest, ImageWiderThanTheFramebufferLimitIsRefused) {
  Particles p = random_particles(10, 1);
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(context().physical_device(), &properties);
  uint32_t too_wide = properties.limits.maxFramebufferWidth + 1;
  FrameRequest r = full_request(p, too_wide, 2, View::Iso);
  try {
    render_with(Renderer::Graphics, p, r);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("maxFramebufferWidth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--size " + std::to_string(too_wide) + "x2"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vki::test
