// Pixel codecs and the CPU combine: lossless round trips, rejection of malformed streams, the
// compact lattice's guarantees (idempotent, monotone, bounded error), and the property that makes
// compositing strategy-independent: min over key images gives the same bits in every order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "composite/codec.hpp"
#include "composite/cpu_combine.hpp"
#include "render/key.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

using Keys = std::vector<uint64_t>;
using Bytes = std::vector<std::byte>;

constexpr uint32_t kOpaque = 0xFFu << 24;

// Colour keys with depths in [1, 100); with `tie_depths` the depths come from a few values, so
// pixels tie in depth and the payload decides.
Keys random_image(size_t pixels, double background, std::mt19937_64& rng, bool tie_depths = false) {
  std::uniform_real_distribution<float> depth(1, 100);
  std::bernoulli_distribution is_background(background);
  Keys keys(pixels);
  for (uint64_t& key : keys) {
    const float d = tie_depths ? 1.0f + static_cast<float>(rng() % 4) : depth(rng);
    key = is_background(rng) ? kBackgroundKey
                             : make_key(d, static_cast<uint32_t>(rng() & 0xFFFFFF) | kOpaque);
  }
  return keys;
}

Bytes encoded(const PixelCodec& codec, const Keys& keys) {
  Bytes out;
  const size_t bytes = codec.encode(keys, out);
  EXPECT_EQ(bytes, out.size());
  return out;
}

Keys decoded(const PixelCodec& codec, const Bytes& bytes, size_t pixels) {
  Keys keys(pixels, 0);
  codec.decode(bytes, keys);
  return keys;
}

size_t sparse_runs(const Keys& keys) {
  size_t covered_stretches = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    covered_stretches += keys[i] != kBackgroundKey && (i == 0 || keys[i - 1] == kBackgroundKey);
  }
  const bool ends_in_background = keys.empty() || keys.back() == kBackgroundKey;
  return covered_stretches + ends_in_background;
}

TEST(Codec, NamesRoundTripAndBadNameIsAUsageError) {
  for (Codec codec : {Codec::Exact, Codec::Sparse, Codec::Compact}) {
    EXPECT_EQ(parse_codec(codec_name(codec)), codec);
  }
  try {
    parse_codec("x");
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--codec: expected exact, sparse or compact, got 'x'");
  }
}

TEST(Codec, ExactAndSparseRoundTripAndSparseCountsBytes) {
  std::mt19937_64 rng(1);
  for (Codec kind : {Codec::Exact, Codec::Sparse}) {
    const PixelCodec codec(kind);
    for (size_t pixels : {0, 1, 7, 4096}) {
      for (double background : {0.0, 0.5, 0.99, 1.0}) {
        SCOPED_TRACE(testing::Message() << codec_name(kind) << " " << pixels << " px, "
                                        << background << " background");
        const Keys keys = random_image(pixels, background, rng);
        Bytes out(3, std::byte{0x5A});  // encode appends
        const size_t bytes = codec.encode(keys, out);
        ASSERT_EQ(out.size(), 3 + bytes);
        EXPECT_LE(bytes, codec.max_encoded_bytes(pixels));
        const Bytes body(out.begin() + 3, out.end());
        EXPECT_EQ(decoded(codec, body, pixels), keys);
        const size_t covered = pixels - std::count(keys.begin(), keys.end(), kBackgroundKey);
        EXPECT_EQ(bytes, kind == Codec::Exact ? 8 * pixels : 8 * covered + 8 * sparse_runs(keys));
      }
    }
  }
}

TEST(Codec, MaxEncodedBytesIsReachedBySparseWorstCases) {
  const PixelCodec sparse(Codec::Sparse);
  EXPECT_EQ(PixelCodec(Codec::Exact).max_encoded_bytes(10), 80u);
  EXPECT_EQ(PixelCodec(Codec::Compact).max_encoded_bytes(10), 40u);
  EXPECT_EQ(sparse.max_encoded_bytes(0), 8u);
  const uint64_t c = make_key(1, kOpaque), b = kBackgroundKey;
  for (const Keys& keys : {Keys(9, c), Keys{c, b, c, b, c}, Keys{c, b, c, b}, Keys{}}) {
    EXPECT_EQ(encoded(sparse, keys).size(), sparse.max_encoded_bytes(keys.size()));
  }
  EXPECT_EQ(encoded(sparse, Keys(9, b)).size(), 8u);  // one run (9, 0)
}

TEST(Codec, DecodeCombineEqualsDecodeThenCombineMin) {
  std::mt19937_64 rng(2);
  for (Codec kind : {Codec::Exact, Codec::Sparse, Codec::Compact}) {
    const PixelCodec codec(kind, {1, 100});
    for (double background : {0.0, 0.5, 0.99, 1.0}) {
      const Keys src = random_image(1000, background, rng, true);
      Keys dst = random_image(1000, 0.5, rng, true);
      codec.quantize(dst);
      const Bytes bytes = encoded(codec, src);
      Keys expected = dst;
      combine_min(expected, decoded(codec, bytes, src.size()));
      codec.decode_combine(bytes, dst);
      EXPECT_EQ(dst, expected) << codec_name(kind) << " " << background;
    }
  }
}

Bytes sparse_run(uint32_t background, uint32_t covered) {
  Bytes bytes(8 + 8 * size_t{covered}, std::byte{0});
  std::memcpy(bytes.data(), &background, 4);
  std::memcpy(bytes.data() + 4, &covered, 4);
  return bytes;
}
Bytes operator+(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Codec, MalformedStreamsThrow) {
  Keys keys(4);
  const auto rejects = [&](Codec kind, const Bytes& bytes) {
    const PixelCodec codec(kind);
    EXPECT_THROW(codec.decode(bytes, keys), Error);
    EXPECT_THROW(codec.decode_combine(bytes, keys), Error);
  };
  rejects(Codec::Exact, Bytes(31));
  rejects(Codec::Exact, Bytes(33));
  rejects(Codec::Compact, Bytes(15));
  rejects(Codec::Compact, Bytes(17));
  Bytes reserved(16, std::byte{0xFF});
  reserved[0] = std::byte{0};  // word 0xFFFFFF00: level 65535 with a colour
  rejects(Codec::Compact, reserved);
  rejects(Codec::Sparse, Bytes{});                              // no run at all
  rejects(Codec::Sparse, Bytes(4));                             // truncated header
  rejects(Codec::Sparse, sparse_run(1, 1));                     // runs stop short
  rejects(Codec::Sparse, sparse_run(0, 2) + Bytes(8));          // truncated keys
  rejects(Codec::Sparse, sparse_run(3, 2));                     // overflows the region
  rejects(Codec::Sparse, sparse_run(0xFFFFFFFF, 5));            // would wrap in 32 bits
  rejects(Codec::Sparse, sparse_run(4, 0) + sparse_run(0, 0));  // trailing run
  rejects(Codec::Sparse, sparse_run(1, 3) + Bytes(1));          // trailing byte
  // Any runs that cover the region exactly decode, canonical or not.
  const PixelCodec sparse(Codec::Sparse);
  EXPECT_EQ(decoded(sparse, sparse_run(1, 1) + sparse_run(0, 1) + sparse_run(1, 0), 4),
            (Keys{kBackgroundKey, 0, 0, kBackgroundKey}));
  EXPECT_THROW(PixelCodec(Codec::Compact, {1, INFINITY}), Error);
}

// Compact's lattice, exercised through the public interface: the stream with every level
// 0..65534 decodes to the level depths.
struct Levels {
  Bytes stream;
  Keys keys;
};
Levels all_levels(const PixelCodec& codec) {
  Levels levels;
  for (uint32_t q = 0; q <= 65534; ++q) {
    const uint32_t word = q << 16;
    const auto* bytes = reinterpret_cast<const std::byte*>(&word);
    levels.stream.insert(levels.stream.end(), bytes, bytes + 4);
  }
  levels.keys = decoded(codec, levels.stream, 65535);
  return levels;
}

const std::vector<DepthRange> kRanges = {{1, 2},
                                         {1e-3f, 1e7f},
                                         {0.9f, 1.1f},
                                         {0.25f, 0.25f + 1e-6f},
                                         {1, std::nextafter(1.0f, 2.0f)},
                                         {5, 5},
                                         {0, 1},
                                         {3, 1},
                                         {0x1.ff9d2ap-4f, 0x1.00f946p-3f}};  // last: step ~ ulp

bool levels_resolve(DepthRange r) {
  return (double{r.hi} - r.lo) / 65534 >= std::nextafter(r.hi, INFINITY) - r.hi;
}

TEST(Compact, EveryLevelRoundTrips) {
  for (DepthRange range : kRanges) {
    SCOPED_TRACE(testing::Message() << "range [" << range.lo << ", " << range.hi << "]");
    const PixelCodec codec(Codec::Compact, range);
    const Levels levels = all_levels(codec);
    const Bytes again = encoded(codec, levels.keys);
    // Levels at least one float apart round-trip exactly; finer ones share floats, and then
    // the quantized key (not the level number) is what must survive.
    if (levels_resolve(range)) {
      EXPECT_TRUE(again == levels.stream);
    }
    EXPECT_EQ(decoded(codec, again, levels.keys.size()), levels.keys);
    EXPECT_TRUE(std::is_sorted(levels.keys.begin(), levels.keys.end()));
    if (!(range.hi > range.lo)) {
      EXPECT_EQ(levels.keys.back(), make_key(range.lo, kOpaque));
    }
  }
}

TEST(Compact, QuantizeIsIdempotentMonotoneAndBounded) {
  std::mt19937_64 rng(3);
  for (DepthRange range : kRanges) {
    SCOPED_TRACE(testing::Message() << "range [" << range.lo << ", " << range.hi << "]");
    const PixelCodec codec(Codec::Compact, range);
    // Depths spread over and a little beyond the range, sorted, so quantized depths must be too.
    const double lo = range.lo, span = std::max(double{range.hi} - lo, 1e-6);
    std::uniform_real_distribution<double> spread(lo - 0.1 * span, lo + 1.1 * span);
    std::vector<float> depths(20000);
    for (float& d : depths) d = std::max(0.0f, static_cast<float>(spread(rng)));
    std::sort(depths.begin(), depths.end());
    Keys keys;
    for (float d : depths) keys.push_back(make_key(d, static_cast<uint32_t>(rng()) | kOpaque));
    Keys once = keys;
    codec.quantize(once);
    Keys twice = once;
    codec.quantize(twice);
    EXPECT_EQ(twice, once);
    EXPECT_EQ(decoded(codec, encoded(codec, once), once.size()), once);
    const double step = range.hi > range.lo ? (double{range.hi} - lo) / 65534 : 0;
    for (size_t i = 0; i < keys.size(); ++i) {
      if (i > 0) {
        ASSERT_LE(key_depth(once[i - 1]), key_depth(once[i]));
      }
      const float d = depths[i], q = key_depth(once[i]);
      if (d < range.lo || d > range.hi) continue;  // clamped, error unbounded by design
      const double error = std::abs(double{q} - d);
      EXPECT_LE(error, step / 2 + (std::nextafter(std::max(d, q), INFINITY) - std::max(d, q)));
    }
  }
}

TEST(Compact, ColourErrorIsBoundedAndAlphaOpaque) {
  const PixelCodec codec(Codec::Compact, {1, 2});
  int worst[3] = {0, 0, 0};
  for (uint32_t v = 0; v < 256; ++v) {
    Keys keys{make_key(1.5f, v | v << 8 | v << 16 | 0x7Fu << 24)};
    codec.quantize(keys);
    const uint32_t rgba = key_payload(keys[0]);
    EXPECT_EQ(rgba >> 24, 255u);
    for (int c = 0; c < 3; ++c) {
      worst[c] = std::max(worst[c], std::abs(static_cast<int>(rgba >> 8 * c & 0xFF) - int(v)));
    }
  }
  EXPECT_LE(worst[0], 4);
  EXPECT_LE(worst[1], 2);
  EXPECT_LE(worst[2], 4);
}

TEST(Codec, ExactAndSparseQuantizeIsANoOp) {
  std::mt19937_64 rng(4);
  const Keys keys = random_image(100, 0.3, rng);
  for (Codec kind : {Codec::Exact, Codec::Sparse}) {
    Keys copy = keys;
    PixelCodec(kind).quantize(copy);
    EXPECT_EQ(copy, keys);
  }
}

Keys fold(const std::vector<Keys>& images, const std::vector<size_t>& order) {
  Keys result(images[0].size(), kBackgroundKey);
  for (size_t i : order) combine_min(result, images[i]);
  return result;
}

// Every strategy combines in its own order; for the images to agree, min over any order must give
// the same bits, through combine_min and through every codec's decode_combine.
TEST(Composite, EveryOrderGivesTheSameBits) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Keys> images(2 + rng() % 7);
    for (Keys& image : images) image = random_image(777, 0.4, rng, trial % 2 == 0);
    DepthRange agreed{INFINITY, -INFINITY};
    for (const Keys& image : images) {
      const DepthRange r = depth_range(image);
      agreed = {std::min(agreed.lo, r.lo), std::max(agreed.hi, r.hi)};
    }
    for (Codec kind : {Codec::Exact, Codec::Sparse, Codec::Compact}) {
      const PixelCodec codec(kind, agreed);
      std::vector<Keys> inputs = images;
      for (Keys& image : inputs) codec.quantize(image);
      std::vector<size_t> order(inputs.size());
      std::iota(order.begin(), order.end(), 0);
      const Keys reference = fold(inputs, order);
      for (int permutation = 0; permutation < 4; ++permutation) {
        std::shuffle(order.begin(), order.end(), rng);
        EXPECT_EQ(fold(inputs, order), reference) << codec_name(kind) << " trial " << trial;
        Keys through_codec(reference.size(), kBackgroundKey);
        for (size_t i : order) codec.decode_combine(encoded(codec, inputs[i]), through_codec);
        EXPECT_EQ(through_codec, reference) << codec_name(kind) << " trial " << trial;
      }
    }
  }
}

TEST(CpuCombine, ThreadedPathEqualsPlainLoop) {
  std::mt19937_64 rng(6);
  const size_t pixels = (size_t{1} << 20) + 4099;
  Keys dst = random_image(pixels, 0.3, rng, true);
  const Keys src = random_image(pixels, 0.3, rng, true);
  Keys expected = dst;
  for (size_t i = 0; i < pixels; ++i) expected[i] = std::min(expected[i], src[i]);
  combine_min(dst, src);
  EXPECT_TRUE(dst == expected);
  Keys small = {3, 1, 4}, other = {2, 7, kBackgroundKey};
  combine_min(small, other);
  EXPECT_EQ(small, (Keys{2, 1, 4}));
  EXPECT_THROW(combine_min(small, Keys(2)), Error);
}

TEST(Codec, DepthRangeCoversFiniteDepthsOnly) {
  const Keys keys{make_key(3, kOpaque), kBackgroundKey, make_key(1.5f, 0), make_key(INFINITY, 1)};
  const DepthRange range = depth_range(keys);
  EXPECT_EQ(range.lo, 1.5f);
  EXPECT_EQ(range.hi, 3.0f);
  for (const Keys& empty : {Keys{}, Keys(5, kBackgroundKey)}) {
    const DepthRange none = depth_range(empty);
    EXPECT_GT(none.lo, none.hi);
  }
}

}  // namespace
}  // namespace vki::composite
