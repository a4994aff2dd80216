// The executor over the local transport with CPU key images: for every strategy, codec and rank
// count, the composite of synthetic key images (with depth ties across ranks) equals the CPU
// min-fold of all images, bit for bit (for compact: of the quantized images).
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <random>

#include "composite/cpu_combine.hpp"
#include "composite/executor.hpp"
#include "composite/local_transport.hpp"
#include "render/key.hpp"
#include "tests/support/forwarding_transport.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

// Rank r's image: ~40% background, depths drawn from a small set so ranks tie often.
std::vector<uint64_t> synthetic_image(int rank, uint32_t w, uint32_t h) {
  std::mt19937_64 rng(1000 + rank);
  std::vector<uint64_t> keys(uint64_t{w} * h, kBackgroundKey);
  for (auto& k : keys) {
    if (rng() % 10 < 4) continue;
    float depth = 1.0f + static_cast<float>(rng() % 16) * 0.25f;
    k = make_key(depth, 0xff000000u | static_cast<uint32_t>(rng() & 0xffffff));
  }
  return keys;
}

std::vector<uint64_t> expected_composite(int ranks, uint32_t w, uint32_t h, Codec codec) {
  std::vector<std::vector<uint64_t>> images;
  DepthRange range{INFINITY, -INFINITY};
  for (int r = 0; r < ranks; ++r) {
    images.push_back(synthetic_image(r, w, h));
    DepthRange d = depth_range(images.back());
    range.lo = std::min(range.lo, d.lo);
    range.hi = std::max(range.hi, d.hi);
  }
  if (!(range.lo <= range.hi)) range = {0, 1};
  PixelCodec pc(codec, range);
  std::vector<uint64_t> result(uint64_t{w} * h, kBackgroundKey);
  for (auto& image : images) {
    pc.quantize(image);
    combine_min(result, image);
  }
  return result;
}

struct Case {
  Strategy strategy;
  std::vector<uint32_t> radix;
};

TEST(Executor, EveryStrategyCodecAndRankCountGivesTheMinFold) {
  const uint32_t w = 23, h = 17;
  const std::vector<Case> cases = {{Strategy::DirectSend, {}},
                                   {Strategy::BinaryTree, {}},
                                   {Strategy::BinarySwap, {}},
                                   {Strategy::RadixK, {}},
                                   {Strategy::Auto, {}}};
  for (int ranks : {1, 2, 3, 4, 5, 6, 7, 8, 12, 19}) {
    // Each rank keeps its buffers over every codec and strategy, as over frames.
    std::vector<CompositeBuffers> buffers(ranks);
    for (Codec codec : {Codec::Exact, Codec::Sparse, Codec::Compact}) {
      std::vector<uint64_t> expected = expected_composite(ranks, w, h, codec);
      for (const Case& c : cases) {
        std::vector<uint64_t> root_keys;
        run_local_ranks(ranks, [&](Transport& t) {
          CpuKeyImage image(w, h, synthetic_image(t.rank(), w, h));
          CompositeOptions options;
          options.strategy = c.strategy;
          options.strategy_options.radix = c.radix;
          options.codec = codec;
          CompositeStats stats = run_composite(t, image, options, buffers[t.rank()]);
          if (t.rank() == 0) {
            root_keys = image.keys();
            EXPECT_EQ(stats.final_region, (Region{0, h}));
          }
        });
        ASSERT_EQ(root_keys, expected)
            << strategy_name(c.strategy) << " " << codec_name(codec) << " ranks=" << ranks;
      }
    }
  }
}

TEST(Executor, WithoutGatherEachRankOwnsItsRegion) {
  const uint32_t w = 9, h = 13;
  for (int ranks : {2, 3, 8, 16}) {  // 16 ranks > 13 rows: some regions are empty
    std::vector<uint64_t> expected = expected_composite(ranks, w, h, Codec::Exact);
    std::vector<int> owners(h, 0);
    std::mutex mutex;
    run_local_ranks(ranks, [&](Transport& t) {
      CpuKeyImage image(w, h, synthetic_image(t.rank(), w, h));
      CompositeOptions options;
      options.strategy = Strategy::BinarySwap;
      options.gather = false;
      CompositeBuffers buffers;
      CompositeStats stats = run_composite(t, image, options, buffers);
      std::lock_guard lock(mutex);
      for (uint32_t row = stats.final_region.row_begin; row < stats.final_region.row_end; ++row) {
        owners[row]++;
        for (uint32_t i = 0; i < w; ++i)
          EXPECT_EQ(image.keys()[row * w + i], expected[row * w + i]) << "row " << row;
      }
    });
    for (uint32_t row = 0; row < h; ++row) EXPECT_EQ(owners[row], 1) << "row " << row;
  }
}

TEST(Executor, BackgroundRegionsTravelAsEmptyMessagesAndSparseSendsLess) {
  const uint32_t w = 64, h = 64;
  uint64_t exact_bytes = 0, sparse_bytes = 0, empty = 0;
  for (Codec codec : {Codec::Exact, Codec::Sparse}) {
    std::mutex mutex;
    run_local_ranks(4, [&](Transport& t) {
      // Rank r covers only rows [16r, 16r + 16): the other ranks' regions are background.
      std::vector<uint64_t> keys(w * h, kBackgroundKey);
      for (uint32_t p = 16 * t.rank() * w; p < (16 * t.rank() + 16) * w; p += 3)
        keys[p] = make_key(2.0f, 0xff0000ffu);
      CpuKeyImage image(w, h, std::move(keys));
      CompositeOptions options;
      options.strategy = Strategy::DirectSend;
      options.codec = codec;
      options.gather = false;
      CompositeBuffers buffers;
      CompositeStats stats = run_composite(t, image, options, buffers);
      std::lock_guard lock(mutex);
      (codec == Codec::Exact ? exact_bytes : sparse_bytes) += stats.bytes_sent();
      empty += stats.rounds[0].empty_messages_sent;
    });
  }
  EXPECT_EQ(exact_bytes, 0u);  // with direct send every region sent is another rank's: empty
  EXPECT_EQ(sparse_bytes, 0u);
  EXPECT_EQ(empty, 2u * 4 * 3);
}

TEST(Executor, RanksWithEmptyImagesDropOut) {
  const uint32_t w = 16, h = 11;
  for (Strategy strategy :
       {Strategy::DirectSend, Strategy::BinarySwap, Strategy::BinaryTree, Strategy::Auto}) {
    // Ranks 0 (the root), 2 and 5 of 7 have nothing in view.
    auto empty = [](int r) { return r == 0 || r == 2 || r == 5; };
    std::vector<uint64_t> expected(w * h, kBackgroundKey);
    for (int r = 0; r < 7; ++r)
      if (!empty(r)) combine_min(expected, synthetic_image(r, w, h));
    std::vector<uint64_t> root_keys;
    std::mutex mutex;
    run_local_ranks(7, [&](Transport& t) {
      bool nothing = empty(t.rank());
      CpuKeyImage image(
          w, h,
          nothing ? std::vector<uint64_t>(w * h, kBackgroundKey) : synthetic_image(t.rank(), w, h));
      CompositeOptions options;
      options.strategy = strategy;
      CompositeBuffers buffers;
      CompositeStats stats = run_composite(t, image, options, buffers, nothing);
      std::lock_guard lock(mutex);
      EXPECT_EQ(stats.participants, 4);
      if (nothing) {
        EXPECT_EQ(stats.bytes_sent(), 0u) << "rank " << t.rank();
      }
      if (t.rank() == 0) root_keys = image.keys();
    });
    EXPECT_EQ(root_keys, expected) << strategy_name(strategy);
  }
}

// A transport that says its messages cost more than their bytes (as cuda-ipc does with every
// rank on one GPU), over another.
class LatencyBoundTransport : public test::ForwardingTransport {
 public:
  using ForwardingTransport::ForwardingTransport;
  const char* name() const override { return "latency-bound"; }
  bool latency_bound() const override { return true; }
};

TEST(Executor, AutoOverALatencyBoundTransportSendsTheFewestMessages) {
  const uint32_t w = 19, h = 11;
  for (int ranks : {1, 2, 3, 4, 5, 8}) {
    const std::vector<uint64_t> expected = expected_composite(ranks, w, h, Codec::Exact);
    std::vector<uint64_t> root_keys;
    uint64_t messages = 0;
    std::mutex mutex;
    run_local_ranks(ranks, [&](Transport& local) {
      LatencyBoundTransport t(local);
      CpuKeyImage image(w, h, synthetic_image(t.rank(), w, h));
      const CompositeOptions options;  // Auto
      EXPECT_EQ(strategy_for(t, options), Strategy::BinaryTree);
      EXPECT_EQ(strategy_for(local, options), Strategy::Auto);
      CompositeOptions direct;
      direct.strategy = Strategy::DirectSend;
      EXPECT_EQ(strategy_for(t, direct), Strategy::DirectSend) << "only Auto is chosen for";
      CompositeBuffers buffers;
      CompositeStats stats = run_composite(t, image, options, buffers);
      EXPECT_EQ(stats.strategy, Strategy::BinaryTree);
      CpuKeyImage again(w, h, synthetic_image(t.rank(), w, h));
      EXPECT_EQ(run_composite(local, again, options, buffers).strategy, Strategy::RadixK);
      std::lock_guard lock(mutex);
      for (const RoundStats& round : stats.rounds) messages += round.messages_sent;
      if (t.rank() == 0) root_keys = image.keys();
    });
    EXPECT_EQ(root_keys, expected) << "ranks=" << ranks;
    // The binary tree's P - 1 messages (its root owns the whole image: the gather sends none),
    // against direct send's P(P - 1) + P - 1.
    EXPECT_EQ(messages, uint64_t(ranks - 1)) << "ranks=" << ranks;
  }
}

TEST(Executor, AgreementNamesTheFailingRank) {
  try {
    run_local_ranks(3, [&](Transport& t) {
      agree(t, "reading input", t.rank() == 2 ? "no such file: data_2.npy" : "");
    });
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("rank 2: no such file"), std::string::npos) << what;
    EXPECT_NE(what.find("1 of 3 ranks"), std::string::npos) << what;
  }
  try {
    run_local_ranks(2, [&](Transport& t) {
      agree_same(t, "the image size", t.rank() == 0 ? "64x64" : "32x32");
    });
    FAIL() << "expected an error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1: 32x32"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vki::composite
