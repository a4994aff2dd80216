// Pass 1's variants that must not change a pixel, in one dense scene: without the early depth
// test, with keys read ahead in pixel batches, and occlusion culling in each of its forms. Each
// renders the scene both ways and compares them bit for bit (test::expect_same_frame); the
// variants against the reference are in test_compute_rasterizer.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "io/generators.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

class ComputeRasterizerTest : public ValidatedTest {};

// The scene of the pass-1 variant tests: 20011 random spheres (radii scaled by `radius_scale`)
// and one big enough for the large pass, with depth and IDs asked for and a splat threshold
// that fast quality uses.
Scene variant_scene(double radius_scale) {
  Particles p = random_particles(20011, 17);
  for (auto& s : p.spheres) s.radius *= radius_scale;
  p.spheres[9] = {0.5, 0.5, 0.5, 0.15};  // a footprint for the large pass
  FrameRequest r = full_request(p, 173, 131, View::Iso);
  r.want_depth = r.want_ids = true;
  r.splat_below_px = 1.5;
  return {"variants", std::move(p), r};
}

// Without the early depth test (every covered pixel straight to its atomicMin) the keys are the
// same bit for bit: the test only skips atomics that could not lower a key.
TEST_F(ComputeRasterizerTest, WithoutEarlyDepthTestTheImageIsTheSame) {
  auto [name, p, r] = variant_scene(1.0);
  const std::vector<RasterOptions> variants = {
      {.screen_bins = ScreenBins::Off},
      {.screen_bins = ScreenBins::On, .deferred_shading = DeferredShading::Off},
      {.screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::On}};
  for (Quality quality : {Quality::Exact, Quality::Fast}) {
    r.quality = quality;
    for (size_t v = 0; v < variants.size(); ++v) {
      RasterOptions without = variants[v];
      without.early_depth_test = false;
      SCOPED_TRACE(testing::Message() << "variant " << v << " quality " << int(quality));
      expect_same_frame(ComputeRasterizer(context(), without).render(p, r),
                        ComputeRasterizer(context(), variants[v]).render(p, r));
    }
  }
}

// Reading kBatchedPixels keys ahead of their updates changes no pixel and no count, in every pass
// that draws footprints: one thread a particle, occlusion culling's survivors (listed,
// binned, gathered per workgroup), shared tiles, fast quality, no early depth test.
TEST_F(ComputeRasterizerTest, BatchedPixelsGiveTheSameImage) {
  auto [name, p, r] = variant_scene(2.5);
  const std::vector<RasterOptions> variants = {
      {.screen_bins = ScreenBins::Off, .occlusion_culling = OcclusionCulling::Off},
      {.screen_bins = ScreenBins::On, .shared_tiles = SharedTiles::On},
      {.occlusion_culling = OcclusionCulling::On,
       .occlusion_survivors = OcclusionSurvivors::Binned},
      {.deferred_shading = DeferredShading::Off,
       .early_depth_test = false,
       .occlusion_culling = OcclusionCulling::On,
       .occlusion_survivors = OcclusionSurvivors::List},
      {.occlusion_culling = OcclusionCulling::On,
       .occlusion_survivors = OcclusionSurvivors::Workgroup}};
  for (Quality quality : {Quality::Exact, Quality::Fast}) {
    r.quality = quality;
    for (size_t v = 0; v < variants.size(); ++v) {
      RasterOptions batched = variants[v], single = variants[v];
      batched.pixel_batch = PixelBatch::On;
      single.pixel_batch = PixelBatch::Off;
      SCOPED_TRACE(testing::Message() << "variant " << v << " quality " << int(quality));
      const Frame a = ComputeRasterizer(context(), batched).render(p, r);
      const Frame b = ComputeRasterizer(context(), single).render(p, r);
      EXPECT_TRUE(a.pixels_batched);
      EXPECT_FALSE(b.pixels_batched);
      expect_same_frame(a, b);
      EXPECT_EQ(a.counts.occluded, b.counts.occluded);
      EXPECT_EQ(a.counts.splats, b.counts.splats);
    }
  }
  // Auto: on GPUs in culled frames whose key image exceeds kAutoBinnedKeyBytes; not in frames
  // that are not culled, nor on CPU devices.
  // (Few particles in the big frames: only the choice is checked there.)
  const bool cpu_device = context().info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  const Particles few = random_particles(1000, 3);
  FrameRequest big = full_request(few, 2049, 2048, View::Iso);
  ASSERT_GT(uint64_t{big.width} * big.height * 8, kAutoBinnedKeyBytes);
  const RasterOptions culled{.occlusion_culling = OcclusionCulling::On};
  EXPECT_EQ(ComputeRasterizer(context(), culled).render(few, big).pixels_batched, !cpu_device);
  EXPECT_FALSE(ComputeRasterizer(context()).render(few, big).pixels_batched);
  EXPECT_FALSE(ComputeRasterizer(context(), culled).render(p, r).pixels_batched);
  EXPECT_THROW(parse_pixel_batch("four"), UsageError);
}

// Every particle is an occluder (common/hiz.glsl): the small spheres right behind a big one are
// all culled, those in front of it and the big one itself none, and the image is as unculled.
TEST_F(ComputeRasterizerTest, OcclusionCullingDropsWhatABigSphereHides) {
  Particles p;
  p.spheres.push_back({0, 0, 0, 1.0});  // ~11.6 pixels across its inner disk
  const int behind = 16;
  for (int k = 0; k < behind; ++k)
    p.spheres.push_back({0.15 * (k % 4) - 0.225, 0.15 * (k / 4) - 0.225, -3.0 - 0.1 * k, 0.1});
  for (int k = 0; k < 9; ++k)  // apart from each other, at one depth
    p.spheres.push_back({0.25 * (k % 3) - 0.25, 0.25 * (k / 3) - 0.25, 3.0, 0.1});
  FrameRequest r;
  r.width = r.height = 256;
  r.camera = {{0, 0, 30}, {0, 0, 0}, {0, 1, 0}, 40};
  r.want_ids = true;
  for (OcclusionSurvivors survivors : {OcclusionSurvivors::Workgroup, OcclusionSurvivors::List}) {
    SCOPED_TRACE(int(survivors));
    RasterOptions on = {.occlusion_culling = OcclusionCulling::On,
                        .occlusion_survivors = survivors};
    RasterOptions off = on;
    off.occlusion_culling = OcclusionCulling::Off;
    const Frame culled = ComputeRasterizer(context(), on).render(p, r);
    EXPECT_EQ(culled.counts.in_view(), p.size());
    EXPECT_EQ(culled.counts.occluded, uint64_t{behind});
    expect_same_frame(culled, ComputeRasterizer(context(), off).render(p, r));
  }
}

// Images of fewer pixels than a hiz tile, or with a column or row of half tiles at each level:
// the tiles past the edge hold no mark and hide nothing, and the image is as unculled.
TEST_F(ComputeRasterizerTest, OcclusionCullingOnTinyAndOddImagesIsTheSame) {
  auto [name, p, r] = variant_scene(40.0);  // spheres of pixels even in these images
  for (auto [width, height] : {std::pair{1u, 1u}, {2u, 1u}, {1u, 3u}, {5u, 3u}, {7u, 6u}}) {
    SCOPED_TRACE(testing::Message() << width << "x" << height);
    FrameRequest small = full_request(p, width, height, View::Iso);
    small.want_ids = small.want_depth = true;
    const Frame culled =
        ComputeRasterizer(context(), {.occlusion_culling = OcclusionCulling::On}).render(p, small);
    EXPECT_TRUE(culled.occlusion_culled);
    if (width * height >= 42u) {
      EXPECT_GT(culled.counts.occluded, 0u);  // whole tiles inside: culling is tested too
    }
    expect_same_frame(culled,
                      ComputeRasterizer(context(), {.occlusion_culling = OcclusionCulling::Off})
                          .render(p, small));
  }
}

// The culling pass's one-load test (dilated_hidden in common/hiz.glsl) at image edges of half
// hiz tiles: a wall of front spheres marks every whole tile and covers every pixel but the last
// column of a 33-pixel-wide image (or the last row of a 33-pixel-high one); spheres behind it,
// in the 3 x 3 window (1.5 pixels of radius) and in the 5 x 5 one (3 pixels), show only there,
// where the tiles of one pixel are never marked. The dilated marks must keep those tiles' marks,
// though they take tiles of no pixel as hiding everything; spheres behind the wall elsewhere are
// culled.
TEST_F(ComputeRasterizerTest, DilatedMarksKeepTheImageEdge) {
  for (bool rows : {false, true}) {
    SCOPED_TRACE(rows ? "the last row" : "the last column");
    FrameRequest r;
    r.width = rows ? 32 : 33;
    r.height = rows ? 33 : 32;
    r.camera = {{0, 0, 30}, {0, 0, 0}, {0, 1, 0}, 40};
    r.want_ids = r.want_depth = true;
    const double pixels_per_tan = r.height / (2.0 * std::tan(20.0 * M_PI / 180.0));
    // A sphere `depth` from the eye of `radius` pixels, whose centre projects to pixel coordinate
    // `across` (x for the column, y for the row) and `along` (the other).
    auto sphere = [&](double across, double along, double depth, double radius) {
      const double x = rows ? along : across, y = rows ? across : along;
      const double scale = depth / pixels_per_tan;
      return Sphere{(x - r.width / 2.0) * scale, (r.height / 2.0 - y) * scale, 30.0 - depth,
                    radius * scale};
    };
    Particles p;
    // Each wall sphere covers its tile's four pixel centres (0.71 pixels away), not those of the
    // next column or row (1.5 away).
    for (int a = 0; a < 16; ++a)
      for (int b = 0; b < 16; ++b) p.spheres.push_back(sphere(2 * a + 1, 2 * b + 1, 30, 1.2));
    const size_t wall = p.spheres.size();
    for (int k = 0; k < 4; ++k) {
      p.spheres.push_back(sphere(31.6, 8 * k + 2.5, 36, 1.5));
      p.spheres.push_back(sphere(31.6, 8 * k + 6.5, 36, 3.0));
    }
    for (int k = 0; k < 7; ++k) p.spheres.push_back(sphere(4 * k + 5, 16, 36, 1.5));  // hidden
    RasterOptions on = {.occlusion_culling = OcclusionCulling::On,
                        .occlusion_survivors = OcclusionSurvivors::List,
                        .marked_runs_every = 1};
    RasterOptions off = on;
    off.occlusion_culling = OcclusionCulling::Off;
    const Frame culled = ComputeRasterizer(context(), on).render(p, r);
    const Frame all = ComputeRasterizer(context(), off).render(p, r);
    expect_same_frame(culled, all);
    std::vector<int> seen(8, 0);  // pixels of the edge showing each sphere behind the wall
    for (uint32_t k = 0; k < 32; ++k) {
      auto id = [&](uint32_t inward) {
        const uint32_t x = rows ? k : r.width - 1 - inward, y = rows ? r.height - 1 - inward : k;
        return all.ids[y * r.width + x];
      };
      const int64_t behind = id(0) - int64_t(wall);
      if (behind >= 0 && behind < 8) ++seen[behind];
      EXPECT_NE(id(1), -1) << "the wall covers the pixel before the edge, at " << k;
    }
    for (int k = 0; k < 8; ++k) EXPECT_GE(seen[k], 1) << "sphere " << k << " behind the wall";
    EXPECT_GE(culled.counts.occluded, 7u);
  }
}

// Occlusion culling drops only spheres that could not lower a key, so the frame is the same bit
// for bit; in a scene this dense it drops many. It never applies to shared tiles.
TEST_F(ComputeRasterizerTest, OcclusionCullingGivesTheSameImage) {
  auto [name, p, r] = variant_scene(2.5);  // overlapping: most spheres hidden
  p.spheres[11].x = std::nan("");          // skipped, and counted so either way
  const std::vector<RasterOptions> variants = {
      {.screen_bins = ScreenBins::Off},
      {.screen_bins = ScreenBins::On, .deferred_shading = DeferredShading::Off},
      {.screen_bins = ScreenBins::On, .chunk_particles = 3000},
      {.screen_bins = ScreenBins::Off, .early_depth_test = false},
      // The survivor list of GPUs, with and without the coarse words; its first marks from every
      // particle, from almost none, and pass 1 in input order or from streams that do not divide
      // its workgroups.
      {.screen_bins = ScreenBins::Off, .occlusion_survivors = OcclusionSurvivors::List},
      {.screen_bins = ScreenBins::Off,
       .occlusion_survivors = OcclusionSurvivors::List,
       .coarse_words = false},
      {.screen_bins = ScreenBins::On,
       .occlusion_survivors = OcclusionSurvivors::List,
       .chunk_particles = 3000},
      {.screen_bins = ScreenBins::On,
       .occlusion_survivors = OcclusionSurvivors::List,
       .marked_runs_every = 1,
       .cull_streams = 1},
      {.screen_bins = ScreenBins::Off,
       .occlusion_survivors = OcclusionSurvivors::List,
       .marked_runs_every = 1000,
       .cull_streams = 7},
      // Pass 1 testing one particle a thread, and a number of them that leaves the last
      // workgroup's batches part empty.
      {.screen_bins = ScreenBins::Off,
       .occlusion_survivors = OcclusionSurvivors::List,
       .cull_batches = 1},
      {.screen_bins = ScreenBins::On,
       .occlusion_survivors = OcclusionSurvivors::List,
       .cull_streams = 3,
       .cull_batches = 5},
      // Pass 1 in parts, the dilated marks rebuilt between them: parts that do not divide its
      // workgroups, and more parts than workgroups.
      {.screen_bins = ScreenBins::Off,
       .occlusion_survivors = OcclusionSurvivors::List,
       .cull_streams = 7,
       .cull_parts = 3},
      {.screen_bins = ScreenBins::On,
       .occlusion_survivors = OcclusionSurvivors::List,
       .cull_batches = 5,
       .cull_parts = kMostCullParts},
      // The list sorted into screen bins: alone, and beside the particles' own binned order in
      // chunks, in bins that do not divide the image.
      {.screen_bins = ScreenBins::Off, .occlusion_survivors = OcclusionSurvivors::Binned},
      {.screen_bins = ScreenBins::On,
       .occlusion_survivors = OcclusionSurvivors::Binned,
       .screen_bins_x = 7,
       .chunk_particles = 3000},
      {.screen_bins = ScreenBins::Off, .occlusion_survivors = OcclusionSurvivors::Workgroup}};
  for (Quality quality : {Quality::Exact, Quality::Fast}) {
    r.quality = quality;
    std::optional<uint64_t> unbinned_occluded;
    for (size_t v = 0; v < variants.size(); ++v) {
      RasterOptions on = variants[v], off = variants[v];
      on.occlusion_culling = OcclusionCulling::On;
      // The ID image would take its colour frame's front first, which hides more than any first
      // marks (OccluderHistoryGivesTheSameImage).
      on.occluder_history = OccluderHistory::Off;
      off.occlusion_culling = OcclusionCulling::Off;
      SCOPED_TRACE(testing::Message() << "variant " << v << " quality " << int(quality));
      const Frame culled = ComputeRasterizer(context(), on).render(p, r);
      const Frame all = ComputeRasterizer(context(), off).render(p, r);
      EXPECT_TRUE(culled.occlusion_culled);
      EXPECT_FALSE(all.occlusion_culled);
      EXPECT_EQ(culled.survivors_binned, on.occlusion_survivors == OcclusionSurvivors::Binned);
      EXPECT_FALSE(all.survivors_binned);
      expect_same_frame(culled, all);
      EXPECT_EQ(culled.counts.splats, all.counts.splats);
      EXPECT_EQ(all.counts.occluded, 0u);
      if (quality == Quality::Exact) {
        EXPECT_GT(culled.counts.occluded, p.size() / 4);
      }
      EXPECT_LT(culled.counts.occluded, culled.counts.in_view());
      // In one chunk what is culled is the same in any order, from any first marks, and
      // however the survivors are drawn and counted (per subgroup, or per workgroup for the
      // list): behind every mark of the chunk, tested after the marks of all (workgroup) or in
      // pass 1 and in the list's test again.
      if (on.chunk_particles == 0) {
        if (!unbinned_occluded) unbinned_occluded = culled.counts.occluded;
        EXPECT_EQ(culled.counts.occluded, *unbinned_occluded);
      }
    }
  }
  // Chunks colored by ID and shaded in pass 1: a chunk drawing another's survivors (a list or
  // bins not emptied between chunks) changes colours.
  for (OcclusionSurvivors survivors : {OcclusionSurvivors::List, OcclusionSurvivors::Binned}) {
    FrameRequest by_id = r;
    by_id.quality = Quality::Exact;
    by_id.style.color_by = ColorBy::Id;
    RasterOptions on = {.screen_bins = ScreenBins::Off,
                        .deferred_shading = DeferredShading::Off,
                        .occlusion_culling = OcclusionCulling::On,
                        .occlusion_survivors = survivors,
                        .chunk_particles = 3000};
    RasterOptions off = on;
    off.occlusion_culling = OcclusionCulling::Off;
    expect_same_frame(ComputeRasterizer(context(), on).render(p, by_id),
                      ComputeRasterizer(context(), off).render(p, by_id));
  }
  EXPECT_THROW(ComputeRasterizer(context(), {.marked_runs_every = kMostMarkedRunsEvery + 1}),
               UsageError);
  EXPECT_THROW(ComputeRasterizer(context(), {.cull_streams = kMostCullStreams + 1}), UsageError);
  EXPECT_THROW(ComputeRasterizer(context(), {.cull_batches = kMostCullBatches + 1}), UsageError);
  EXPECT_THROW(ComputeRasterizer(context(), {.cull_parts = kMostCullParts + 1}), UsageError);
  const Frame tiles = ComputeRasterizer(context(), {.screen_bins = ScreenBins::On,
                                                    .shared_tiles = SharedTiles::On,
                                                    .occlusion_culling = OcclusionCulling::On})
                          .render(p, r);
  EXPECT_FALSE(tiles.occlusion_culled);
  EXPECT_EQ(tiles.counts.occluded, 0u);
  // Auto: on a CPU device from kAutoOcclusionCpuParticlesPerPixel particles a pixel, on a GPU
  // from kAutoOcclusionParticlesPerPixel and only where the key image is too large for the
  // cache (kAutoBinnedKeyBytes).
  ASSERT_GT(double(p.size()), kAutoOcclusionParticlesPerPixel * 173 * 131);
  const bool cpu_device = context().info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_EQ(ComputeRasterizer(context()).render(p, r).occlusion_culled, cpu_device);
  FrameRequest thinner = full_request(p, 400, 400, View::Iso);  // 0.125 a pixel
  ASSERT_GT(double(p.size()), kAutoOcclusionCpuParticlesPerPixel * 400 * 400);
  ASSERT_LT(double(p.size()), kAutoOcclusionParticlesPerPixel * 400 * 400);
  EXPECT_EQ(ComputeRasterizer(context()).render(p, thinner).occlusion_culled, cpu_device);
  FrameRequest sparse = full_request(p, 600, 600, View::Iso);
  ASSERT_LT(double(p.size()), kAutoOcclusionCpuParticlesPerPixel * 600 * 600);
  EXPECT_FALSE(ComputeRasterizer(context()).render(p, sparse).occlusion_culled);
  EXPECT_THROW(parse_occlusion_culling("mostly"), UsageError);
  EXPECT_THROW(parse_occlusion_survivors("global"), UsageError);
  EXPECT_EQ(parse_occlusion_survivors("list"), OcclusionSurvivors::List);
  EXPECT_EQ(parse_occlusion_survivors("binned"), OcclusionSurvivors::Binned);
}

// Pass 1 with a survivor list reads from cull_streams places of the input at once. Past the
// device's workgroups in one dimension the grid is split over two and may hold more workgroups
// than the streams (here one more for 7 streams): those must read nothing, so that every
// particle is tested, counted and drawn once.
TEST_F(ComputeRasterizerTest, CullStreamsReadEveryParticleOnce) {
  // More workgroups than one dimension of a grid holds where that is small (lavapipe: 65535); a
  // GPU's 2^31 - 1 would be 2.7e11 particles, so there the grid stays in one dimension.
  const uint64_t limit = context().info().max_compute_work_group_count[0];
  Particles p = random_particles((std::min<uint64_t>(limit, 65535) + 1000) * 128, 5);
  for (Sphere& s : p.spheres) s.radius = 0.04;  // ~2 pixels: most hidden
  const FrameRequest r = full_request(p, 40, 30, View::Iso);
  // One particle a thread, so that the workgroups are as many as the particles' runs of 128.
  RasterOptions options = {.occlusion_culling = OcclusionCulling::On,
                           .occlusion_survivors = OcclusionSurvivors::List,
                           .cull_streams = 1,
                           .cull_batches = 1};
  const Frame in_order = ComputeRasterizer(context(), options).render(p, r);
  EXPECT_GT(in_order.counts.occluded, p.size() / 4);
  options.cull_streams = 7;
  const Frame streamed = ComputeRasterizer(context(), options).render(p, r);
  expect_same_frame(streamed, in_order);
  EXPECT_EQ(streamed.counts.culled, in_order.counts.culled);
  EXPECT_EQ(streamed.counts.occluded, in_order.counts.occluded);
}

// Where pass 1 keeps nearly every sphere, each subgroup's queue fills nearly to its end (close
// to a subgroup's worth every batch, over the most batches a thread): every kept sphere is
// still marked and drawn, the large one handed to pass 2 too.
TEST_F(ComputeRasterizerTest, FullCullQueuesDrawEverySphere) {
  auto [name, p, r] = variant_scene(0.15);  // about a pixel across: few hidden
  r.width = 640;
  r.height = 480;
  r.quality = Quality::Exact;
  RasterOptions on = {.occlusion_culling = OcclusionCulling::On,
                      .occlusion_survivors = OcclusionSurvivors::List,
                      .cull_batches = kMostCullBatches};
  RasterOptions off = on;
  off.occlusion_culling = OcclusionCulling::Off;
  const Frame culled = ComputeRasterizer(context(), on).render(p, r);
  EXPECT_GT(culled.counts.in_view() - culled.counts.occluded, p.size() * 8 / 10);  // kept
  expect_same_frame(culled, ComputeRasterizer(context(), off).render(p, r));
}

// The marks of the frame before (RasterOptions::occluder_history) change only what is culled:
// frames of moved particles, of fewer, and of another size draw what a rasterizer without them
// draws, in one chunk and in several. They find at least as many hidden in these scenes: a
// pixel's depth bounds its tile closer than any sphere's centre, and in several chunks they mark
// spheres of later chunks too. In the scene drawn again they find more (a history that marks
// nothing fails here: a pipeline without the marks' constants lost them on lavapipe). A colour
// frame of a size the last one did not have takes none; an ID image takes what its own colour
// frame showed.
TEST_F(ComputeRasterizerTest, OccluderHistoryGivesTheSameImage) {
  auto [name, p, r] = variant_scene(2.5);  // big spheres: most hidden
  Particles moved = p, fewer = p, reversed = p;
  for (size_t i = 0; i < moved.size(); ++i) moved.spheres[i].x += 0.02 * std::sin(double(i));
  // Every index the history holds names another sphere: it marks less well, never wrongly.
  std::reverse(reversed.spheres.begin(), reversed.spheres.end());
  std::reverse(reversed.scalar.begin(), reversed.scalar.end());
  std::reverse(reversed.global_index.begin(), reversed.global_index.end());
  fewer.spheres.resize(p.size() / 3);
  if (!fewer.scalar.empty()) fewer.scalar.resize(fewer.spheres.size());
  if (!fewer.global_index.empty()) fewer.global_index.resize(fewer.spheres.size());
  FrameRequest colour = r, smaller = r;
  colour.want_ids = false;
  smaller.width = 97;
  smaller.want_ids = false;
  for (uint64_t chunk : {uint64_t{0}, uint64_t{3000}}) {
    SCOPED_TRACE(testing::Message() << "chunk particles " << chunk);
    RasterOptions plain = {.occlusion_culling = OcclusionCulling::On,
                           .occlusion_survivors = OcclusionSurvivors::List,
                           .occluder_history = OccluderHistory::Off,
                           .chunk_particles = chunk};
    RasterOptions history = plain;
    history.occluder_history = OccluderHistory::On;
    ComputeRasterizer with(context(), history), without(context(), plain);
    EXPECT_FALSE(with.render(p, colour).occluder_history);  // no frame before
    for (const Particles* next : {&moved, &fewer, &p, &reversed}) {
      const Frame a = with.render(*next, r), b = without.render(*next, r);
      EXPECT_TRUE(a.occluder_history);
      expect_same_frame(a, b);
      EXPECT_EQ(a.counts.culled, b.counts.culled);
      if (next == &p) {
        EXPECT_GT(a.counts.occluded, b.counts.occluded);
      } else if (next != &reversed) {
        EXPECT_GE(a.counts.occluded, b.counts.occluded);
      }
    }
    const Frame other = with.render(p, smaller);
    EXPECT_FALSE(other.occluder_history);
    expect_same_frame(other, without.render(p, smaller));
    // After a frame of another size only the ID image, after its own colour frame, has one.
    const Frame ids = with.render(moved, r);
    EXPECT_TRUE(ids.occluder_history);
    expect_same_frame(ids, without.render(moved, r));
    with.render(p, smaller);
    EXPECT_FALSE(with.render(p, colour).occluder_history);
  }
}

// Auto takes the history where the survivors are listed (GPUs with full subgroups), not where
// they are gathered per workgroup (CPU devices); On and Off hold on either path.
TEST_F(ComputeRasterizerTest, OccluderHistoryAutoFollowsTheList) {
  auto [name, p, r] = variant_scene(2.5);
  r.want_ids = false;
  const bool listed = survivors_listed(OcclusionSurvivors::Auto, context().info());
  ComputeRasterizer automatic(context(), {.occlusion_culling = OcclusionCulling::On});
  automatic.render(p, r);
  EXPECT_EQ(automatic.render(p, r).occluder_history, listed);
  ComputeRasterizer asked(context(), {.occlusion_culling = OcclusionCulling::On,
                                      .occlusion_survivors = OcclusionSurvivors::Workgroup,
                                      .occluder_history = OccluderHistory::On});
  asked.render(p, r);
  EXPECT_TRUE(asked.render(p, r).occluder_history);
  ComputeRasterizer off(context(), {.occlusion_culling = OcclusionCulling::On,
                                    .occluder_history = OccluderHistory::Off});
  off.render(p, r);
  EXPECT_FALSE(off.render(p, r).occluder_history);
  EXPECT_THROW(parse_occluder_history("sometimes"), UsageError);
}

}  // namespace
}  // namespace vki::test
