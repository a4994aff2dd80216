// The compute rasterizer against the double-precision reference ray caster: random scenes over
// several seeds, sizes (odd ones included), cameras and footprint paths. Tolerances (issue 2):
// ID images differ in < 0.1% of pixels (silhouette ties only), and where IDs agree the depth
// differs by < 1e-5 relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/generators.hpp"
#include "io/spatial_order.hpp"
#include "render/compute_rasterizer.hpp"
#include "shaders/common/raster_params.glsl"
#include "tests/reference/ray_caster.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

Frame check_scene(const Scene& s, RasterOptions options = {}) {
  Frame frame = ComputeRasterizer(context(), options).render(s.particles, s.request);
  test::expect_matches_reference(s.name, frame, s.particles, s.request);
  return frame;
}

class ComputeRasterizerTest : public ValidatedTest {};

TEST_F(ComputeRasterizerTest, RandomScenesMatchReference) {
  struct Case {
    uint64_t n, seed;
    uint32_t w, h;
    View view;
  };
  for (Case k : {Case{2000, 1, 97, 61, View::Iso}, Case{3000, 7, 128, 128, View::Front},
                 Case{500, 42, 200, 90, View::Top}, Case{1500, 3, 61, 97, View::Side}}) {
    Particles p = random_particles(k.n, k.seed);
    Scene s{"random_" + std::to_string(k.n) + "_" + std::to_string(k.seed), p,
            full_request(p, k.w, k.h, k.view)};
    s.request.style.color_by = ColorBy::Scalar;
    check_scene(s);
  }
}

TEST_F(ComputeRasterizerTest, CloseCameraWithSpheresAroundTheEye) {
  // The eye sits inside the cloud: spheres behind it, beside it (crossing the eye plane) and
  // containing it all occur, and wide footprints go through the large pass.
  Particles p = random_particles(800, 11);
  Scene s{"close_camera", p, full_request(p, 120, 80, View::Iso)};
  s.request.camera.eye = {0.5, 0.45, 0.52};
  s.request.camera.target = {0.9, 0.9, 0.6};
  s.request.camera.fov_y_deg = 75;
  s.request.style.color_by = ColorBy::Id;
  const Frame f = check_scene(s);
  // At the default threshold (1024 pixels a box) the near spheres take the large pass, the rest
  // stay on the one-thread path.
  EXPECT_GT(f.counts.large, 0u);
  EXPECT_LT(f.counts.large, f.counts.in_view());
}

TEST_F(ComputeRasterizerTest, EveryFootprintPathGivesTheSameImage) {
  Particles p = lattice_particles(6, 5, 4);
  p.spheres.push_back({0.5, 0.5, 0.5, 0.3});  // one big sphere among small ones
  p.scalar.push_back(0.5);
  Scene s{"lattice_paths", p, full_request(p, 101, 77, View::Iso)};
  s.request.style.shading = Shading::Lambert;
  // Without occlusion culling, and with it and its survivor list (the GPUs' path, on any device):
  // the culling pass hands the large on to pass 2.
  for (OcclusionCulling culling : {OcclusionCulling::Off, OcclusionCulling::On}) {
    SCOPED_TRACE(int(culling));
    const RasterOptions base{.occlusion_culling = culling,
                             .occlusion_survivors = OcclusionSurvivors::List};
    uint64_t large_counts[4], i = 0;
    for (uint32_t threshold : {0u, 400u, 1u << 30}) {
      RasterOptions options = base;
      options.large_threshold = threshold;  // all large, mixed, all small
      large_counts[i++] = check_scene(s, options).counts.large;
    }
    RasterOptions overflow = base;  // tile items run out: the rest go to the whole-particle list
    overflow.large_threshold = 0;
    overflow.large_tile_capacity = 7;
    large_counts[i++] = check_scene(s, overflow).counts.large;
    EXPECT_EQ(large_counts[0], p.size());
    EXPECT_GT(large_counts[1], 0u);
    EXPECT_LT(large_counts[1], p.size());
    EXPECT_EQ(large_counts[2], 0u);
    EXPECT_EQ(large_counts[3], p.size());
  }
}

TEST_F(ComputeRasterizerTest, MortonOrderGivesTheSameImage) {
  Particles p = random_particles(4000, 21);
  Particles sorted = p;
  sort_morton(sorted);
  FrameRequest r = full_request(p, 90, 70, View::Iso);
  for (ColorBy by : {ColorBy::Scalar, ColorBy::Id}) {
    r.style.color_by = by;
    ComputeRasterizer rasterizer(context());
    Frame a = rasterizer.render(p, r), b = rasterizer.render(sorted, r);
    EXPECT_EQ(a.ids, b.ids);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(a.depth, b.depth);
  }
}

// Screen-binned order changes only the order in which pass 1 reads the particles: same keys,
// same counters. The scene has particles the bins must still route to the passes that skip or
// cull them (invalid, behind the eye), big spheres for the large pass, and a count that leaves
// the last binning workgroup partly empty.
TEST_F(ComputeRasterizerTest, ScreenBinnedOrderGivesTheSameImage) {
  Particles p = random_particles(10007, 5);
  p.spheres[3].x = std::nan("");
  p.spheres[4].radius = -1;
  p.spheres[5] = {0.5, -2.0, 0.5, 0.01};  // behind the eye of the close camera below
  p.spheres[6] = {0.4, 0.6, 0.5, 0.2};    // a footprint for the large pass
  FrameRequest r = full_request(p, 133, 71, View::Iso);
  p.spheres[7] = {3e38, -3e38, 3e38, 1.0};  // finite, but its projection overflows
  r.want_depth = r.want_ids = true;
  for (bool close : {false, true}) {
    if (close) {
      r.camera.eye = {0.5, -0.3, 0.5};
      r.camera.target = {0.5, 0.5, 0.5};
      r.camera.fov_y_deg = 70;
    }
    for (ColorBy by : {ColorBy::Scalar, ColorBy::Id}) {
      r.style.color_by = by;
      RasterOptions off_options{.screen_bins = ScreenBins::Off, .large_threshold = 16};
      RasterOptions on_options{
          .screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::On, .large_threshold = 16};
      RasterOptions global_options = on_options;
      global_options.shared_tiles = SharedTiles::Off;
      Frame off = ComputeRasterizer(context(), off_options).render(p, r);
      Frame on = ComputeRasterizer(context(), on_options).render(p, r);
      Frame global = ComputeRasterizer(context(), global_options).render(p, r);
      EXPECT_FALSE(off.screen_binned);
      EXPECT_TRUE(on.screen_binned && global.screen_binned);
      EXPECT_EQ(on.shared_tiles, context().info().shared_int64_atomics);
      EXPECT_FALSE(global.shared_tiles);
      expect_same_frame(on, off);
      expect_same_frame(global, off);
      EXPECT_EQ(on.counts.skipped, 2u);
      EXPECT_GT(on.counts.large, 0u);
    }
  }
  // Auto bins once the key image exceeds kAutoBinnedKeyBytes, and binned frames still match
  // the reference.
  Particles few = random_particles(300, 8);
  FrameRequest small = full_request(few, 64, 48, View::Iso);
  FrameRequest big = full_request(few, 2049, 2048, View::Iso);
  ASSERT_GT(uint64_t{big.width} * big.height * 8, kAutoBinnedKeyBytes);
  EXPECT_FALSE(ComputeRasterizer(context()).render(few, small).screen_binned);
  EXPECT_TRUE(ComputeRasterizer(context()).render(few, big).screen_binned);
  // ... but not when culled, unless asked to.
  const Frame culled =
      ComputeRasterizer(context(), {.occlusion_culling = OcclusionCulling::On}).render(few, big);
  EXPECT_TRUE(culled.occlusion_culled && !culled.screen_binned);
  // Its survivor list is binned instead, where it is a list (auto: on GPUs).
  const bool cpu_device = context().info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_EQ(culled.survivors_binned, !cpu_device);
  const Frame listed =
      ComputeRasterizer(context(), {.occlusion_culling = OcclusionCulling::On,
                                    .occlusion_survivors = OcclusionSurvivors::List})
          .render(few, big);
  EXPECT_TRUE(listed.occlusion_culled && !listed.survivors_binned);
  expect_same_frame(culled, listed);
  const Frame both = ComputeRasterizer(context(), {.screen_bins = ScreenBins::On,
                                                   .occlusion_culling = OcclusionCulling::On})
                         .render(few, big);
  EXPECT_TRUE(both.occlusion_culled && both.screen_binned);
  expect_same_frame(culled, both);
  Scene s{"screen_binned", p, full_request(p, 97, 61, View::Front)};
  EXPECT_TRUE(check_scene(s, {.screen_bins = ScreenBins::On}).screen_binned);
  // Any bin count from one to the most gives the same image; 0 and more are refused.
  Frame reference = ComputeRasterizer(context(), {.screen_bins = ScreenBins::Off}).render(p, r);
  for (uint32_t bins_x : {1u, 7u, 16u, glsl::kMaxScreenBinsX}) {
    RasterOptions options{
        .screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::Off, .screen_bins_x = bins_x};
    SCOPED_TRACE(testing::Message() << bins_x << " bins across");
    expect_same_frame(ComputeRasterizer(context(), options).render(p, r), reference);
  }
  for (uint32_t bins_x : {0u, glsl::kMaxScreenBinsX + 1})
    EXPECT_THROW(ComputeRasterizer(context(), {.screen_bins_x = bins_x}), UsageError);
}

// Shared key tiles: a bin's segments of kSegmentParticles each merge into the same keys, and
// spheres crossing the 64-pixel bin edges draw their outside pixels straight into the key image.
// Crowding every particle into a few bins gives bins of several segments.
TEST_F(ComputeRasterizerTest, SharedTilesGiveTheSameImage) {
  if (!context().info().shared_int64_atomics) GTEST_SKIP() << "no 64-bit shared atomics";
  Particles p = random_particles(40009, 11);
  for (uint64_t i = 0; i < p.size(); i += 2) {  // half of them in one corner
    p.spheres[i].x = 0.05 + 0.1 * (p.spheres[i].x - 0.5) * 0.2;
    p.spheres[i].y = 0.05 + 0.1 * (p.spheres[i].y - 0.5) * 0.2;
  }
  p.spheres[1].radius = std::nan("");
  p.spheres[3] = {0.5, 0.5, 0.5, 0.12};  // a footprint for the large pass
  FrameRequest r = full_request(p, 301, 197, View::Front);
  r.want_depth = r.want_ids = true;
  const RasterOptions tiles{.screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::On};
  for (Quality quality : {Quality::Exact, Quality::Fast}) {
    r.quality = quality;
    Frame off = ComputeRasterizer(context(), {.screen_bins = ScreenBins::Off}).render(p, r);
    Frame on = ComputeRasterizer(context(), tiles).render(p, r);
    EXPECT_TRUE(on.shared_tiles);
    expect_same_frame(on, off);
    EXPECT_EQ(on.counts.skipped, 1u);
  }
  Scene s{"shared_tiles", p, full_request(p, 160, 130, View::Iso)};
  EXPECT_TRUE(check_scene(s, tiles).shared_tiles);
  // Auto leaves them off (docs/performance.md).
  EXPECT_FALSE(
      ComputeRasterizer(context(), {.screen_bins = ScreenBins::On}).render(p, r).shared_tiles);
  EXPECT_THROW(parse_shared_tiles("yes"), UsageError);
  // Up to kScreenBins bins of 64 x 64 pixels: 4096 x 4096 and 8192 x 2048 fit, bigger does not
  // (then the bins draw straight into the key image).
  EXPECT_TRUE(shared_tiles_fit(1, 1));
  EXPECT_TRUE(shared_tiles_fit(4096, 4096));
  EXPECT_TRUE(shared_tiles_fit(8192, 2048));
  EXPECT_FALSE(shared_tiles_fit(4097, 4096));
  EXPECT_FALSE(shared_tiles_fit(UINT32_MAX, 1));
}

// Past two million particles the binning workgroups take more than 1024 each (up to 16384):
// the same image as without bins, with and without shared tiles.
TEST_F(ComputeRasterizerTest, BigBinningGroupsGiveTheSameImage) {
  EXPECT_EQ(glsl::bin_group_items(1), 1024u);
  EXPECT_EQ(glsl::bin_group_items(2048 * 1024), 1024u);
  EXPECT_EQ(glsl::bin_group_items(2048 * 1024 + 1), 1280u);
  EXPECT_EQ(glsl::bin_group_items(100000000), 16384u);
  EXPECT_EQ(glsl::bin_group_items(UINT32_MAX - 1), 16384u);
  EXPECT_EQ(bin_groups(100000000), 6104u);
  Particles p = random_particles(3000017, 13);
  for (Sphere& s : p.spheres) s.radius *= 0.1;
  p.spheres[17].z = std::nan("");
  ASSERT_EQ(glsl::bin_group_items(static_cast<uint32_t>(p.size())), 1536u);
  FrameRequest r = full_request(p, 150, 110, View::Iso);
  r.want_ids = true;
  Frame off = ComputeRasterizer(context(), {.screen_bins = ScreenBins::Off}).render(p, r);
  for (SharedTiles tiles : {SharedTiles::Off, SharedTiles::On}) {
    Frame on = ComputeRasterizer(context(), {.screen_bins = ScreenBins::On, .shared_tiles = tiles})
                   .render(p, r);
    EXPECT_TRUE(on.screen_binned);
    expect_same_frame(on, off);
    EXPECT_EQ(on.counts.skipped, 1u);
  }
}

// The survivor list is binned in a grid sized before its count is known: as many workgroups as
// any count up to the list's capacity needs, at most 2048 until each takes 16384 items.
TEST(ScreenBinGroups, TheSurvivorListsGridHoldsAnyCount) {
  EXPECT_EQ(most_bin_groups(0), 0u);
  EXPECT_EQ(most_bin_groups(1), 1u);
  EXPECT_EQ(most_bin_groups(1025), 2u);
  EXPECT_EQ(most_bin_groups(100000000), 6104u);
  EXPECT_EQ(most_bin_groups(uint64_t{1} << 31), 131072u);
  for (uint64_t capacity : {uint64_t{3000}, uint64_t{2048 * 1024 + 1}, uint64_t{40000000}}) {
    uint64_t most = 0;
    for (uint64_t n = 0; n <= capacity; n += 1 + n / 4096) most = std::max(most, bin_groups(n));
    EXPECT_EQ(std::max(most, bin_groups(capacity)), most_bin_groups(capacity)) << capacity;
  }
}

// More particles than one buffer holds go up in chunks rendered in turn into the same keys:
// same image, IDs and counters as one buffer, with and without screen bins (and shared tiles) and
// global IDs, and again after a smaller upload reuses the buffers. (The graphics renderer's twin of
// this test is in test_graphics_renderer.cpp, whose lavapipe pipelines need leak checks off.)
TEST_F(ComputeRasterizerTest, ChunkedUploadGivesTheSameImage) {
  Particles p = random_particles(10007, 9);
  p.spheres[3].radius = std::nan("");
  p.spheres[6] = {0.4, 0.6, 0.5, 0.2};  // a footprint for the large pass
  FrameRequest r = full_request(p, 120, 90, View::Iso);
  r.want_depth = r.want_ids = true;
  r.style.color_by = ColorBy::Scalar;  // each chunk uploads its own slice of the scalars
  for (bool global_ids : {false, true}) {
    if (global_ids)
      for (uint32_t i = 0; i < p.size(); ++i) p.global_index.push_back(3 * i + 1);
    for (auto [bins, tiles] : {std::pair{ScreenBins::Off, SharedTiles::Off},
                               {ScreenBins::On, SharedTiles::Off},
                               {ScreenBins::On, SharedTiles::On}}) {
      RasterOptions whole{.screen_bins = bins, .shared_tiles = tiles, .large_threshold = 16};
      RasterOptions chunked = whole;
      chunked.chunk_particles = 1000;
      ComputeRasterizer chunked_rasterizer(context(), chunked);
      for (uint64_t n : {p.size(), uint64_t{2500}}) {
        Particles q = p;
        q.spheres.resize(n);
        q.scalar.resize(n);
        if (global_ids) q.global_index.resize(n);
        Frame a = ComputeRasterizer(context(), whole).render(q, r);
        Frame b = chunked_rasterizer.render(q, r);
        SCOPED_TRACE(testing::Message() << "n " << n << " global ids " << global_ids);
        expect_same_frame(a, b);
        EXPECT_EQ(b.counts.skipped, 1u);
      }
    }
  }
  EXPECT_NE(std::count(p.global_index.begin(), p.global_index.end(), 30001u), 0);
}

// Deferred shading (pass 1 writes index keys, shade.comp lights each pixel once) against
// shading in pass 1: the same colours, depths, IDs and counters bit for bit, for exact and fast
// quality (shade.comp knows a splat by the splat rule), the large pass, bins, shared tiles,
// several chunks, and global IDs coloured by ID. The graphics renderer's twin of this test is in
// test_graphics_renderer.cpp.
TEST_F(ComputeRasterizerTest, DeferredShadingGivesTheSameImage) {
  Particles p = random_particles(20011, 13);
  p.spheres[5].radius = -1;
  p.spheres[7] = {0.5, 0.5, 0.5, 0.15};  // a footprint for the large pass
  for (uint32_t i = 0; i < p.size(); ++i) p.global_index.push_back(2 * i + 5);
  FrameRequest r = full_request(p, 211, 157, View::Iso);
  r.want_depth = r.want_ids = true;
  r.splat_below_px = 1.5;  // fast quality: most of these spheres become splats
  const std::vector<RasterOptions> variants = {
      {.screen_bins = ScreenBins::Off},
      {.screen_bins = ScreenBins::On},
      {.screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::On},
      {.screen_bins = ScreenBins::On, .chunk_particles = 3000}};
  for (ColorBy by : {ColorBy::Scalar, ColorBy::Id}) {
    for (Quality quality : {Quality::Exact, Quality::Fast}) {
      r.style.color_by = by;
      r.quality = quality;
      for (size_t v = 0; v < variants.size(); ++v) {
        RasterOptions in_pass = variants[v], deferred = variants[v];
        in_pass.deferred_shading = DeferredShading::Off;
        deferred.deferred_shading = DeferredShading::On;
        Frame a = ComputeRasterizer(context(), in_pass).render(p, r);
        Frame b = ComputeRasterizer(context(), deferred).render(p, r);
        SCOPED_TRACE(testing::Message()
                     << "variant " << v << " colour by " << int(by) << " quality " << int(quality));
        EXPECT_FALSE(a.deferred_shading);
        EXPECT_TRUE(b.deferred_shading);
        expect_same_frame(a, b);
        EXPECT_EQ(b.counts.skipped, 1u);
        if (quality == Quality::Fast) {
          EXPECT_GT(b.counts.splats, 1000u);
        }
      }
    }
  }
  // Auto: on, on every device (docs/performance.md).
  EXPECT_TRUE(ComputeRasterizer(context()).render(p, r).deferred_shading);
  EXPECT_THROW(parse_deferred_shading("sometimes"), UsageError);
}

// Exact depth ties between two particles: deferred shading keeps the smaller index (the
// reference's rule), shading in pass 1 the smaller RGBA8 (docs/architecture.md).
TEST_F(ComputeRasterizerTest, DeferredShadingTiesGoToTheSmallerIndex) {
  Particles both;
  both.spheres = {{0.5, 0.5, 0.5, 0.2}, {0.5, 0.5, 0.5, 0.2}};
  both.scalar = {1.0, 0.0};
  FrameRequest r = full_request(both, 48, 48, View::Front);
  r.style.color_by = ColorBy::Scalar;
  r.style.scalar_range = {{0.0, 1.0}};
  auto render = [&](const Particles& p, DeferredShading deferred) {
    return ComputeRasterizer(context(), {.deferred_shading = deferred}).render(p, r);
  };
  Particles first = both, second = both;
  first.spheres.pop_back();
  first.scalar.pop_back();
  second.spheres.erase(second.spheres.begin());
  second.scalar.erase(second.scalar.begin());
  const Frame a = render(first, DeferredShading::Off), b = render(second, DeferredShading::Off);
  ASSERT_NE(a.rgba, b.rgba);
  EXPECT_EQ(render(both, DeferredShading::On).rgba, a.rgba);
  std::vector<uint32_t> smaller(a.rgba.size());
  for (size_t i = 0; i < smaller.size(); ++i) smaller[i] = std::min(a.rgba[i], b.rgba[i]);
  EXPECT_EQ(render(both, DeferredShading::Off).rgba, smaller);
}

// A particle count the device memory cannot hold is refused up front, with what it needs.
TEST(ParticleMemory, RefusalSaysHowMuchIsNeeded) {
  vk::DeviceInfo info;
  info.name = "small card";
  info.device_local_heap_bytes = 1000000;
  Particles p = random_particles(100000, 1);
  p.source = "random:100000";
  try {
    check_particle_memory(info, p, true, 50000, 100 * 50);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("random:100000: 100000 particles need 2680000 bytes"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("small card has 1000000 bytes"), std::string::npos)
        << e.what();
  }
  info.device_local_heap_bytes = 2680000;
  EXPECT_NO_THROW(check_particle_memory(info, p, true, 50000, 100 * 50));
}

// The survivor list's culling pass needs full subgroups: where a device cannot promise them,
// auto gathers per workgroup and an explicit list is refused, naming why.
TEST(SurvivorList, NeedsFullSubgroups) {
  vk::DeviceInfo gpu;
  gpu.type = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  gpu.subgroup_size = 32;
  gpu.compute_full_subgroups = true;
  EXPECT_TRUE(survivors_listed(OcclusionSurvivors::Auto, gpu));
  EXPECT_TRUE(survivors_listed(OcclusionSurvivors::Binned, gpu));
  EXPECT_FALSE(survivors_listed(OcclusionSurvivors::Workgroup, gpu));
  vk::DeviceInfo cpu = gpu;
  cpu.type = VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_FALSE(survivors_listed(OcclusionSurvivors::Auto, cpu));
  EXPECT_TRUE(survivors_listed(OcclusionSurvivors::List, cpu));

  vk::DeviceInfo no_full = gpu;
  no_full.compute_full_subgroups = false;
  vk::DeviceInfo wide = gpu;
  wide.subgroup_size = 256;  // wider than the pass's workgroups of 128
  for (const vk::DeviceInfo& device : {no_full, wide}) {
    EXPECT_FALSE(survivors_listed(OcclusionSurvivors::Auto, device));
    try {
      survivors_listed(OcclusionSurvivors::List, device);
      FAIL() << "expected UsageError";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--occlusion-survivors list: the device cannot "
                                           "require full subgroups of 128 invocations"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_FALSE(vk::full_subgroups_of(vk::DeviceInfo{}, 128));  // subgroup size unknown
}

TEST_F(ComputeRasterizerTest, SharedBufferRenderMatchesReference) {
  // Zero copy: float32 positions relative to an origin near the scene, in a buffer another API
  // would write; the renderer reads them in place.
  Particles p = random_particles(3000, 17);
  const glm::dvec3 origin{0.5, 0.5, 0.5};
  std::vector<float> packed, scalars;
  for (size_t i = 0; i < p.size(); ++i) {
    const Sphere& s = p.spheres[i];
    for (double v : {s.x - origin.x, s.y - origin.y, s.z - origin.z, s.radius})
      packed.push_back(static_cast<float>(v));
    scalars.push_back(static_cast<float>(p.scalar[i]));
  }
  vk::Buffer spheres(context(), packed.size() * 4, vk::MemoryIntent::DeviceLocal);
  vk::Buffer values(context(), scalars.size() * 4, vk::MemoryIntent::DeviceLocal);
  spheres.upload(std::as_bytes(std::span(packed)));
  values.upload(std::as_bytes(std::span(scalars)));
  FrameRequest r = full_request(p, 96, 72, View::Iso);
  r.style.color_by = ColorBy::Scalar;
  auto draw = [&](ComputeRasterizer& one) {
    Frame frame;
    one.use_shared({&spheres, &values, p.size(), origin, scalar_range(r.style, p)}, r, frame);
    one.render_keys(r, Payload::Color, frame);
    one.resolve(r, frame);
    one.render_keys(r, Payload::Id, frame);
    one.read_ids(frame);
    return frame;
  };
  ComputeRasterizer rasterizer(context());
  Frame f = draw(rasterizer);
  EXPECT_EQ(f.counts.input, p.size());
  expect_matches_reference("shared_buffer", f, p, r);
  // Read in pieces (as a buffer of more than kMostChunkParticles is): the same frame.
  ComputeRasterizer pieces(context(), {.chunk_particles = 1000});
  expect_same_frame(draw(pieces), f);
  SharedSpheres too_small{&spheres, nullptr, p.size() + 1, origin};
  EXPECT_THROW(rasterizer.use_shared(too_small, r, f), UsageError);
}

TEST_F(ComputeRasterizerTest, ComparisonDetectsAWrongImage) {
  // The reference comparison must be able to fail: move one visible sphere and compare.
  Particles p = lattice_particles(4, 4, 4);
  FrameRequest r = full_request(p, 80, 80, View::Front);
  Frame frame = ComputeRasterizer(context()).render(p, r);
  Particles moved = p;
  moved.spheres[0].x += 0.05;
  Comparison c = compare(frame, reference_render(moved, r));
  EXPECT_GT(c.id_mismatch_fraction, 1e-3);
}

TEST_F(ComputeRasterizerTest, InvalidParticlesAreSkippedAndCounted) {
  Particles p = random_particles(300, 5);
  Scene clean{"invalid_clean", p, full_request(p, 64, 64, View::Iso)};
  ComputeRasterizer rasterizer(context());
  Frame before = rasterizer.render(clean.particles, clean.request);
  Particles dirty = p;
  const double nan = std::nan("");
  dirty.spheres.push_back({nan, 0.5, 0.5, 0.1});
  dirty.spheres.push_back({0.5, INFINITY, 0.5, 0.1});
  dirty.spheres.push_back({0.5, 0.5, 0.5, 0.0});
  dirty.spheres.push_back({0.5, 0.5, 0.5, -1.0});
  dirty.spheres.push_back({0.5, 0.5, 0.5, nan});
  dirty.scalar.resize(dirty.spheres.size(), 0.5);
  Frame after = rasterizer.render(dirty, clean.request);
  EXPECT_EQ(after.counts.skipped, 5u);
  EXPECT_EQ(after.counts.input, 305u);
  EXPECT_EQ(before.rgba, after.rgba);
  EXPECT_EQ(before.ids, after.ids);
}

TEST_F(ComputeRasterizerTest, RepeatedRendersAreBitIdentical) {
  Particles p = random_particles(5000, 9);
  FrameRequest r = full_request(p, 96, 64, View::Iso);
  ComputeRasterizer rasterizer(context());
  Frame a = rasterizer.render(p, r);
  Frame b = rasterizer.render(p, r);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(0, std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)));
}

// A rasterizer keeps its buffers at the largest image so far; a smaller frame after a larger one
// clears and reads only its own keys, and gives what a fresh rasterizer gives.
TEST_F(ComputeRasterizerTest, FramesOfChangingSizeGiveWhatFreshRasterizersGive) {
  Particles p = random_particles(4000, 13);
  ComputeRasterizer kept(context());
  for (auto [w, h] : {std::pair{200u, 150u}, {61u, 43u}, {97u, 61u}, {200u, 150u}, {1u, 1u}}) {
    FrameRequest r = full_request(p, w, h, View::Iso);
    r.want_ids = true;
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    expect_same_frame(kept.render(p, r), ComputeRasterizer(context()).render(p, r));
  }
}

// The large pass's tile items outlive a frame. A footprint whose items would run past the
// capacity goes whole to the particle list, and the slots it was given below the capacity must
// not be read as items: here they hold what the frame before left, items of particles this
// frame does not have (small spheres of one item each; its own big sphere needs more items than
// there are).
TEST_F(ComputeRasterizerTest, OverflowingTileItemsDoNotDrawWhatTheLastFrameLeft) {
  Particles before = random_particles(200, 29);
  for (Sphere& s : before.spheres) s.radius = 0.02;
  Particles big;
  big.spheres = {{0.5, 0.5, 0.5, 0.4}};
  FrameRequest r = full_request(before, 512, 384, View::Iso);
  r.want_ids = true;
  RasterOptions options;
  options.large_threshold = 0;
  options.large_tile_capacity = 3;
  ComputeRasterizer kept(context(), options);
  kept.render(before, r);
  const Frame after = kept.render(big, r);
  EXPECT_EQ(after.counts.large, 1u);
  for (int64_t id : after.ids) ASSERT_LE(id, 0);
  expect_same_frame(after, ComputeRasterizer(context(), options).render(big, r));
}

// Readback::Later leaves the decoded colour on the device; read_rgba brings the same pixels.
TEST_F(ComputeRasterizerTest, LaterReadbackGivesTheSamePixels) {
  Particles p = random_particles(3000, 4);
  FrameRequest r = full_request(p, 80, 48, View::Iso);
  ComputeRasterizer rasterizer(context());
  std::vector<uint32_t> none;
  EXPECT_THROW(rasterizer.read_rgba(none), Error) << "nothing resolved yet";
  const Frame now = rasterizer.render(p, r);
  Frame later;
  rasterizer.upload(p, r, later);
  rasterizer.render_keys(r, Payload::Color, later);
  rasterizer.resolve(r, later, Readback::Later);
  EXPECT_TRUE(later.rgba.empty());
  std::vector<uint32_t> rgba(7, 0u);  // any earlier contents and size
  rasterizer.read_rgba(rgba);
  EXPECT_EQ(rgba, now.rgba);
  EXPECT_EQ(0, std::memcmp(later.depth.data(), now.depth.data(), now.depth.size() * 4));
}

TEST_F(ComputeRasterizerTest, EmptySceneIsBackground) {
  Particles p;
  FrameRequest r = full_request(p, 16, 9, View::Iso);
  r.style.background_rgba = 0xff010203u;
  Frame f = ComputeRasterizer(context()).render(p, r);
  EXPECT_EQ(f.counts.input, 0u);
  for (uint32_t v : f.rgba) ASSERT_EQ(v, 0xff010203u);
  for (int64_t id : f.ids) ASSERT_EQ(id, -1);
  for (float d : f.depth) ASSERT_TRUE(std::isinf(d));
}

TEST_F(ComputeRasterizerTest, TooLargeImageIsRefusedWithTheLimit) {
  Particles p = random_particles(10, 1);
  ComputeRasterizer rasterizer(context());
  FrameRequest r = full_request(p, 65536, 65536, View::Iso);
  try {
    rasterizer.render(p, r);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--size 65536x65536"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vki::test
