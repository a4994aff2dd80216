// Pixel codecs (see codec.hpp for the contract). Wire formats, all little-endian:
//   exact   — the keys as they are, 8 bytes each.
//   sparse  — runs that cover the region exactly, each
//               u32 background_count, u32 covered_count, covered_count keys (8 bytes each).
//             Runs are maximal, so every run but the last has covered_count > 0; an
//             all-background (or empty) region is the single run (pixels, 0).
//   compact — one u32 a pixel, (q16 << 16) | rgb565, where q16 in [0, 65534] is the depth's level
//             on the agreed DepthRange and rgb565 the colour rounded to nearest. 0xFFFFFFFF is
//             background; any other word with q16 == 65535 is reserved, hence malformed.
// Compact keeps colour only, so ID images (payload = particle index) must never use it.
#include "composite/codec.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "render/key.hpp"
#include "util/error.hpp"

namespace vki::composite {

// The wire formats are little-endian and are written with memcpy of host integers.
static_assert(std::endian::native == std::endian::little);

namespace {

constexpr std::array<std::pair<Codec, const char*>, 3> kCodecNames{
    {{Codec::Exact, "exact"}, {Codec::Sparse, "sparse"}, {Codec::Compact, "compact"}}};

constexpr size_t kKeyBytes = sizeof(uint64_t);
constexpr size_t kRunHeaderBytes = 2 * sizeof(uint32_t);
constexpr size_t kCompactBytes = sizeof(uint32_t);
constexpr uint32_t kTopLevel = 65534;  // levels are 0..kTopLevel; 65535 marks background
constexpr uint32_t kCompactBackground = 0xFFFFFFFF;

template <typename T>
T load(const std::byte* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}
template <typename T>
void store(std::byte* at, T value) {
  std::memcpy(at, &value, sizeof value);
}

// The 65535 depth levels of a DepthRange. index() is q = round((d - lo) / (hi - lo) * 65534),
// clamped (with the division folded into one scale factor, which keeps it monotone in d), and
// nominal(q) = float(lo + q * (hi - lo) / 65534). Both are monotone, being built from correctly
// rounded operations, and that is what level() relies on.
class DepthLattice {
 public:
  explicit DepthLattice(DepthRange range) : lo_(range.lo) {
    // A collapsed or empty range (every rank all background) puts every depth on level 0.
    if (range.hi > range.lo) {
      const double span = double{range.hi} - double{range.lo};
      scale_ = kTopLevel / span;
      step_ = span / kTopLevel;
    }
  }

  uint32_t index(float depth) const {
    const double t = (double{depth} - lo_) * scale_;
    if (!(t > 0)) return 0;  // also catches NaN
    if (t >= kTopLevel) return kTopLevel;
    return static_cast<uint32_t>(std::nearbyint(t));
  }

  // The depth level q decodes to, chosen so that level(index(level(q))) == level(q): quantizing
  // a quantized key must not move it. Where float spacing is coarser than the levels, several q
  // round to one float that indexes back to another q; index(nominal(.)) is monotone on a finite
  // set, so iterating it from q reaches a fixed point q* (in one step in practice), and every q on
  // the way shares level nominal(q*). Where the levels are at least one float apart, q* == q.
  float level(uint32_t q) const {
    for (;;) {
      const float depth = nominal(q);
      const uint32_t back = index(depth);
      if (back == q) return depth;
      q = back;
    }
  }

 private:
  float nominal(uint32_t q) const { return static_cast<float>(lo_ + q * step_); }

  double lo_;
  double scale_ = 0, step_ = 0;
};

// RGB565 rounded to nearest; expanded back by bit replication, which maps 0 to 0 and the top
// code to 255 and round-trips every code, so colour quantization is idempotent.
uint32_t to_565(uint32_t rgba) {
  const auto round_to = [](uint32_t c8, uint32_t top) { return (c8 * top + 127) / 255; };
  return round_to(rgba & 0xFF, 31) << 11 | round_to(rgba >> 8 & 0xFF, 63) << 5 |
         round_to(rgba >> 16 & 0xFF, 31);
}
uint32_t from_565(uint32_t rgb) {
  const uint32_t r5 = rgb >> 11 & 31, g6 = rgb >> 5 & 63, b5 = rgb & 31;
  const uint32_t r8 = r5 << 3 | r5 >> 2, g8 = g6 << 2 | g6 >> 4, b8 = b5 << 3 | b5 >> 2;
  return r8 | g8 << 8 | b8 << 16 | 0xFFu << 24;
}

uint32_t compact_word(const DepthLattice& lattice, uint64_t key) {
  if (key == kBackgroundKey) return kCompactBackground;
  return lattice.index(key_depth(key)) << 16 | to_565(key_payload(key));
}
uint64_t compact_key(const DepthLattice& lattice, uint32_t word) {
  if (word == kCompactBackground) return kBackgroundKey;
  VKI_REQUIRE(word >> 16 <= kTopLevel, Error,
              "compact codec: reserved word 0x" << std::hex << word << " in the stream");
  return make_key(lattice.level(word >> 16), from_565(word & 0xFFFF));
}

void require_length(const char* codec, size_t got, size_t expected) {
  VKI_REQUIRE(got == expected, Error,
              codec << " codec: " << got << " bytes, expected " << expected);
}

// decode() and decode_combine() differ only in how a decoded key lands in its pixel, and in
// whether sparse background runs are written at all.
template <bool kCombine>
void put(uint64_t& pixel, uint64_t key) {
  if constexpr (kCombine) {
    pixel = std::min(pixel, key);
  } else {
    pixel = key;
  }
}

template <bool kCombine>
void decode_sparse(std::span<const std::byte> bytes, std::span<uint64_t> keys) {
  size_t at = 0, filled = 0;
  do {
    VKI_REQUIRE(bytes.size() - at >= kRunHeaderBytes, Error,
                "sparse codec: stream ends inside a run header at byte " << at);
    const uint64_t background = load<uint32_t>(bytes.data() + at);
    const uint64_t covered = load<uint32_t>(bytes.data() + at + sizeof(uint32_t));
    at += kRunHeaderBytes;
    VKI_REQUIRE(background + covered <= keys.size() - filled, Error,
                "sparse codec: run of " << background << " + " << covered << " pixels at pixel "
                                        << filled << " overflows the " << keys.size()
                                        << "-pixel region");
    VKI_REQUIRE((bytes.size() - at) / kKeyBytes >= covered, Error,
                "sparse codec: stream ends inside a run of " << covered << " keys");
    if constexpr (!kCombine) {
      std::fill_n(keys.begin() + filled, background, kBackgroundKey);
    }
    filled += background;
    for (uint64_t i = 0; i < covered; ++i, ++filled, at += kKeyBytes) {
      put<kCombine>(keys[filled], load<uint64_t>(bytes.data() + at));
    }
  } while (filled < keys.size());
  VKI_REQUIRE(at == bytes.size(), Error,
              "sparse codec: " << bytes.size() - at << " trailing bytes after the region");
}

template <bool kCombine>
void decode_any(Codec codec, DepthRange range, std::span<const std::byte> bytes,
                std::span<uint64_t> keys) {
  switch (codec) {
    case Codec::Exact:
      require_length("exact", bytes.size(), keys.size() * kKeyBytes);
      for (size_t i = 0; i < keys.size(); ++i) {
        put<kCombine>(keys[i], load<uint64_t>(bytes.data() + i * kKeyBytes));
      }
      return;
    case Codec::Sparse:
      decode_sparse<kCombine>(bytes, keys);
      return;
    case Codec::Compact: {
      require_length("compact", bytes.size(), keys.size() * kCompactBytes);
      const DepthLattice lattice(range);
      for (size_t i = 0; i < keys.size(); ++i) {
        put<kCombine>(keys[i],
                      compact_key(lattice, load<uint32_t>(bytes.data() + i * kCompactBytes)));
      }
      return;
    }
  }
}

}  // namespace

Codec parse_codec(const std::string& text) {
  for (const auto& [codec, name] : kCodecNames) {
    if (text == name) return codec;
  }
  throw UsageError("--codec: expected exact, sparse or compact, got '" + text + "'");
}

const char* codec_name(Codec codec) {
  for (const auto& [known, name] : kCodecNames) {
    if (known == codec) return name;
  }
  throw Error("codec_name: unknown codec " + std::to_string(static_cast<int>(codec)));
}

DepthRange depth_range(std::span<const uint64_t> keys) {
  DepthRange range{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (uint64_t key : keys) {
    const float depth = key_depth(key);  // background reads as +inf and is skipped with it
    if (std::isfinite(depth)) {
      range.lo = std::min(range.lo, depth);
      range.hi = std::max(range.hi, depth);
    }
  }
  return range;
}

PixelCodec::PixelCodec(Codec codec, DepthRange range) : codec_(codec), range_(range) {
  // lo > hi is the agreed range of an all-background frame and is fine; an open-ended range
  // would give no finite levels.
  VKI_REQUIRE(codec != Codec::Compact || !(range.hi > range.lo) ||
                  (std::isfinite(range.lo) && std::isfinite(range.hi)),
              Error,
              "compact codec: depth range [" << range.lo << ", " << range.hi << "] is not finite");
}

void PixelCodec::quantize(std::span<uint64_t> keys) const {
  if (codec_ != Codec::Compact) return;
  const DepthLattice lattice(range_);
  for (uint64_t& key : keys) key = compact_key(lattice, compact_word(lattice, key));
}

size_t PixelCodec::encode(std::span<const uint64_t> keys, std::vector<std::byte>& out) const {
  const size_t start = out.size();
  out.resize(start + max_encoded_bytes(keys.size()));
  const size_t written = encode(keys, std::span(out).subspan(start));
  out.resize(start + written);
  return written;
}

size_t PixelCodec::encode(std::span<const uint64_t> keys, std::span<std::byte> out) const {
  VKI_REQUIRE(out.size() >= max_encoded_bytes(keys.size()), Error,
              "encode: " << out.size() << " bytes may not hold " << keys.size() << " keys");
  std::byte* at = out.data();
  switch (codec_) {
    case Codec::Exact: {
      const auto raw = std::as_bytes(keys);
      at = std::copy(raw.begin(), raw.end(), at);
      break;
    }
    case Codec::Sparse: {
      VKI_REQUIRE(keys.size() <= std::numeric_limits<uint32_t>::max(), Error,
                  "sparse codec: region of " << keys.size() << " pixels exceeds the u32 counts");
      size_t i = 0;
      do {
        const size_t background_begin = i;
        while (i < keys.size() && keys[i] == kBackgroundKey) ++i;
        const size_t covered_begin = i;
        while (i < keys.size() && keys[i] != kBackgroundKey) ++i;
        store(at, static_cast<uint32_t>(covered_begin - background_begin));
        store(at + sizeof(uint32_t), static_cast<uint32_t>(i - covered_begin));
        at += kRunHeaderBytes;
        const auto raw = std::as_bytes(keys.subspan(covered_begin, i - covered_begin));
        at = std::copy(raw.begin(), raw.end(), at);
      } while (i < keys.size());
      break;
    }
    case Codec::Compact: {
      const DepthLattice lattice(range_);
      for (uint64_t key : keys) {
        store(at, compact_word(lattice, key));
        at += kCompactBytes;
      }
      break;
    }
  }
  return static_cast<size_t>(at - out.data());
}

void PixelCodec::decode(std::span<const std::byte> bytes, std::span<uint64_t> keys) const {
  decode_any<false>(codec_, range_, bytes, keys);
}

void PixelCodec::decode_combine(std::span<const std::byte> bytes, std::span<uint64_t> keys) const {
  decode_any<true>(codec_, range_, bytes, keys);
}

size_t PixelCodec::max_encoded_bytes(size_t pixels) const {
  switch (codec_) {
    case Codec::Exact:
      return pixels * kKeyBytes;
    case Codec::Compact:
      return pixels * kCompactBytes;
    case Codec::Sparse:
      // Every run after the first starts with at least one background pixel, so
      // runs <= 1 + background pixels and runs + covered <= pixels + 1: the worst case is
      // 8 * (pixels + 1), reached by all-covered and by alternating regions alike.
      static_assert(kRunHeaderBytes == kKeyBytes);
      return (pixels + 1) * kKeyBytes;
  }
  throw Error("max_encoded_bytes: unknown codec");
}

}  // namespace vki::composite
