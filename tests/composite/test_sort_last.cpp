// The invariant the design rests on: for every rank count, strategy, lossless codec, combine
// backend and partition, the sort-last composite is bit-identical to the single-rank render
// (colour, depth and IDs), because min over keys does not care who rendered what. Virtual ranks
// (local transport) share the lavapipe device here, or the GPU on a GPU machine.
#include <gtest/gtest.h>

#include <cstring>
#include <mutex>
#include <set>

#include "composite/local_transport.hpp"
#include "composite/partition.hpp"
#include "composite/sort_last.hpp"
#include "io/generators.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

using namespace composite;

FrameRequest make_request(const Particles& p) {
  FrameRequest r;
  r.width = 61;
  r.height = 43;
  r.camera = fit_view(View::Iso, particle_bounds(p), r.width, r.height);
  r.want_rgba = r.want_depth = r.want_ids = true;
  r.style.color_by = ColorBy::Id;  // the most partition-sensitive colouring
  return r;
}

// The root's frame; rank r works in workspaces[r], which the caller may keep over frames.
Frame composite_frame(const Particles& all, const FrameRequest& request, int ranks,
                      Partition partition, const SortLastOptions& options,
                      std::vector<SortLastWorkspace>& workspaces) {
  Frame root;
  std::mutex mutex;
  run_local_ranks(ranks, [&](Transport& t) {
    ComputeRasterizer rasterizer(context());
    Particles share = take_share(all, partition, t.rank(), ranks);
    SortLastFrame out = render_sort_last(t, context(), rasterizer, share, request, options,
                                         workspaces.at(t.rank()));
    std::lock_guard lock(mutex);
    if (t.rank() == 0) {
      root = out.frame;
      EXPECT_EQ(out.totals.input, all.size());
    }
  });
  return root;
}

Frame composite_frame(const Particles& all, const FrameRequest& request, int ranks,
                      Partition partition, const SortLastOptions& options) {
  std::vector<SortLastWorkspace> fresh(ranks);
  return composite_frame(all, request, ranks, partition, options, fresh);
}

class SortLast : public ValidatedTest {};

TEST_F(SortLast, BitIdenticalToSingleRankRender) {
  Particles all = random_particles(700, 17);
  // Two particles at the very same place, an exact depth tie that different ranks may own.
  all.spheres.push_back({0.5, 0.5, 0.5, 0.08});
  all.spheres.push_back({0.5, 0.5, 0.5, 0.08});
  all.scalar.resize(all.spheres.size(), 0.5);
  const FrameRequest request = make_request(all);
  const Frame single = ComputeRasterizer(context()).render(all, request);
  std::set<int64_t> visible(single.ids.begin(), single.ids.end());
  ASSERT_GT(visible.size(), 50u) << "the scene must show many particles to test anything";

  const Partition partitions[] = {Partition::SlabX, Partition::SlabY, Partition::SlabZ,
                                  Partition::Interleaved, Partition::Random};
  int checked = 0;
  for (int ranks : {1, 2, 3, 4, 5, 6, 7, 8}) {
    {
      // Kept over the cases, as over frames: every backend and codec reuses the others' memory.
      std::vector<SortLastWorkspace> workspaces(ranks);
      for (Strategy strategy :
           {Strategy::DirectSend, Strategy::BinaryTree, Strategy::BinarySwap, Strategy::RadixK}) {
        for (Codec codec : {Codec::Exact, Codec::Sparse}) {
          // Partitions and backends rotate over the cases (each rank count sees all five
          // partitions and both backends) to keep the sweep short.
          const Partition partition = partitions[checked % 5];
          SortLastOptions options;
          options.composite.strategy = strategy;
          options.composite.codec = codec;
          options.backend = (checked % 2) ? CombineBackend::Vulkan : CombineBackend::Cpu;
          Frame f = composite_frame(all, request, ranks, partition, options, workspaces);
          std::string what = std::string(strategy_name(strategy)) + " " + codec_name(codec) + " " +
                             partition_name(partition) + " " +
                             combine_backend_name(options.backend) +
                             " ranks=" + std::to_string(ranks);
          ASSERT_EQ(f.rgba, single.rgba) << what;
          ASSERT_EQ(f.ids, single.ids) << what;
          ASSERT_EQ(0, std::memcmp(f.depth.data(), single.depth.data(), f.depth.size() * 4))
              << what;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 8 * 4 * 2);
}

// Frames of changing size, codec and backend through the same workspaces give what fresh ones
// give, and a frame the same as the last allocates nothing more.
TEST_F(SortLast, WorkspacesKeptOverChangingFramesGiveTheImagesOfFreshOnes) {
  Particles all = random_particles(400, 21);
  struct Case {
    uint32_t width, height;
    Codec codec;
    CombineBackend backend;
  };
  const Case cases[] = {{61, 43, Codec::Exact, CombineBackend::Vulkan},
                        {150, 97, Codec::Sparse, CombineBackend::Vulkan},
                        {33, 20, Codec::Compact, CombineBackend::Cpu},
                        {150, 97, Codec::Exact, CombineBackend::Cpu},
                        {61, 43, Codec::Compact, CombineBackend::Vulkan}};
  const int ranks = 3;
  std::vector<SortLastWorkspace> kept(ranks);
  for (const Case& c : cases) {
    FrameRequest request = make_request(all);
    request.width = c.width;
    request.height = c.height;
    request.camera = fit_view(View::Iso, particle_bounds(all), c.width, c.height);
    SortLastOptions options;
    options.composite.strategy = Strategy::BinarySwap;
    options.composite.codec = c.codec;
    options.backend = c.backend;
    const std::string what = std::to_string(c.width) + "x" + std::to_string(c.height) + " " +
                             codec_name(c.codec) + " " + combine_backend_name(c.backend);
    const Frame fresh = composite_frame(all, request, ranks, Partition::SlabX, options);
    const Frame reused = composite_frame(all, request, ranks, Partition::SlabX, options, kept);
    ASSERT_FALSE(fresh.rgba.empty()) << what;
    EXPECT_EQ(reused.rgba, fresh.rgba) << what;
    EXPECT_EQ(reused.ids, fresh.ids) << what;
    EXPECT_EQ(0, std::memcmp(reused.depth.data(), fresh.depth.data(), fresh.depth.size() * 4))
        << what;
    std::vector<size_t> held;
    for (const SortLastWorkspace& w : kept) held.push_back(w.messages.bytes_held());
    composite_frame(all, request, ranks, Partition::SlabX, options, kept);
    for (int r = 0; r < ranks; ++r)
      EXPECT_EQ(kept[r].messages.bytes_held(), held[r]) << what << ": rank " << r << " grew";
  }
  EXPECT_GT(kept[0].messages.bytes_held(), 150u * 97 * 8 / 2) << "the root received halves";
}

TEST_F(SortLast, CompactStaysWithinItsErrorAndIsTheSameForEveryStrategy) {
  Particles all = random_particles(500, 3);
  FrameRequest request = make_request(all);
  request.want_ids = false;
  const Frame exact = ComputeRasterizer(context()).render(all, request);
  SortLastOptions options;
  options.composite.codec = Codec::Compact;
  options.backend = CombineBackend::Cpu;
  Frame first;
  for (Strategy strategy : {Strategy::DirectSend, Strategy::BinarySwap, Strategy::RadixK}) {
    options.composite.strategy = strategy;
    Frame f = composite_frame(all, request, 4, Partition::Interleaved, options);
    if (first.rgba.empty()) first = f;
    EXPECT_EQ(f.rgba, first.rgba) << strategy_name(strategy);  // lossy, but order-independent
  }
  size_t differing = 0, max_channel_error = 0;
  for (size_t p = 0; p < exact.rgba.size(); ++p) {
    if (exact.rgba[p] == first.rgba[p]) continue;
    ++differing;
    for (int c = 0; c < 3; ++c) {
      int a = (exact.rgba[p] >> (8 * c)) & 255, b = (first.rgba[p] >> (8 * c)) & 255;
      max_channel_error = std::max<size_t>(max_channel_error, std::abs(a - b));
    }
  }
  // RGB565 alone moves a channel by at most 4 (red, blue) or 2 (green); a pixel whose visible
  // particle changed through depth quantization may differ more, and such pixels are rare.
  size_t pixels = exact.rgba.size();
  size_t changed_particle = 0;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int((exact.rgba[p] >> (8 * c)) & 255) -
                                       int((first.rgba[p] >> (8 * c)) & 255)));
    changed_particle += worst > 4;
  }
  EXPECT_LT(double(changed_particle) / pixels, 0.01);
  std::printf("compact: %zu of %zu pixels differ from exact, %zu by more than RGB565 rounding\n",
              differing, pixels, changed_particle);
  (void)max_channel_error;
}

TEST_F(SortLast, RanksThatDisagreeFailBeforeAnyExchange) {
  Particles all = random_particles(50, 1);
  try {
    run_local_ranks(3, [&](Transport& t) {
      FrameRequest request = make_request(all);
      if (t.rank() == 1) request.width = 32;
      ComputeRasterizer rasterizer(context());
      SortLastWorkspace workspace;
      render_sort_last(t, context(), rasterizer, all, request, {}, workspace);
    });
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("ranks disagree"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rank 1: 32x43"), std::string::npos) << e.what();
  }
}

TEST_F(SortLast, MoreRanksThanRowsWork) {
  Particles all = random_particles(200, 5);
  FrameRequest request = make_request(all);
  request.width = 4;
  request.height = 3;
  const Frame single = ComputeRasterizer(context()).render(all, request);
  for (Strategy strategy : {Strategy::DirectSend, Strategy::BinarySwap, Strategy::RadixK}) {
    SortLastOptions options;
    options.composite.strategy = strategy;
    Frame f = composite_frame(all, request, 8, Partition::Interleaved, options);
    EXPECT_EQ(f.rgba, single.rgba) << strategy_name(strategy);
    EXPECT_EQ(f.ids, single.ids) << strategy_name(strategy);
  }
}

// A rank whose image nobody reads (an in situ frame without an output file) composites but
// decodes nothing; the keys it leaves are still the composite.
TEST_F(SortLast, ARankThatDecodesNothingStillComposites) {
  Particles all = random_particles(300, 9);
  FrameRequest request = make_request(all);
  SortLastOptions options;
  options.decode = false;
  for (bool ids : {true, false}) {
    request.want_ids = ids;
    const Frame single = ComputeRasterizer(context()).render(all, request);
    run_local_ranks(3, [&](Transport& t) {
      ComputeRasterizer rasterizer(context());
      Particles share = take_share(all, Partition::SlabX, t.rank(), 3);
      SortLastWorkspace workspace;
      SortLastFrame out =
          render_sort_last(t, context(), rasterizer, share, request, options, workspace);
      EXPECT_TRUE(out.frame.rgba.empty() && out.frame.depth.empty() && out.frame.ids.empty());
      EXPECT_FALSE(out.frame.timings.resolve_ms.has_value()) << "rank " << t.rank();
      EXPECT_EQ(out.totals.input, all.size());
      // Without IDs the colour keys stay in the key buffer: decoding them now gives the image.
      if (t.rank() == 0 && !ids) {
        rasterizer.resolve(request, out.frame, Readback::Now);
        EXPECT_EQ(out.frame.rgba, single.rgba);
        EXPECT_EQ(out.frame.depth, single.depth);
      }
    });
  }
}

}  // namespace
}  // namespace vki::test
