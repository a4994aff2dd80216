// Pixel codecs: how a region of 64-bit keys travels between ranks.
//   exact   — 8 bytes a pixel, lossless.
//   sparse  — only covered pixels travel: runs of (background count, covered count, keys);
//             lossless. Cost ~ 8 bytes per covered pixel + 8 bytes per run.
//   compact — 4 bytes a pixel: 16-bit depth quantized over a depth range every rank agrees on,
//             and RGB565 colour; lossy. Keys are first projected onto the compact lattice in
//             place (quantize()), which is idempotent, so min stays associative and every
//             strategy still gives the same image for compact; its error against exact is
//             measured in the compositing benchmark.
// decode() of an encoded region reproduces exactly the keys encode() saw (after quantize() for
// compact). Background is kBackgroundKey (UINT64_MAX) in every codec.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vki::composite {

enum class Codec { Exact, Sparse, Compact };

Codec parse_codec(const std::string& text);
const char* codec_name(Codec codec);

// The depth interval compact quantizes over; ranks agree on it before compositing.
struct DepthRange {
  float lo = 0, hi = 1;
};
// The min/max finite depth of `keys` (a rank's contribution to the agreed range); lo > hi if the
// image is all background.
DepthRange depth_range(std::span<const uint64_t> keys);

class PixelCodec {
 public:
  PixelCodec(Codec codec, DepthRange range = {});
  DepthRange range() const { return range_; }  // the agreed depth range (compact)
  Codec codec() const { return codec_; }

  // Compact only: projects colour keys onto what 4 bytes can carry. No-op for the others.
  void quantize(std::span<uint64_t> keys) const;
  // Appends the encoding of `keys` to `out`; returns the number of bytes appended.
  size_t encode(std::span<const uint64_t> keys, std::vector<std::byte>& out) const;
  // Writes the encoding into `out`, at least max_encoded_bytes(keys.size()) long; returns its
  // length.
  size_t encode(std::span<const uint64_t> keys, std::span<std::byte> out) const;
  // Decodes `bytes` (one encode() result) into exactly `keys.size()` keys; throws vki::Error if
  // the bytes are malformed or the wrong length.
  void decode(std::span<const std::byte> bytes, std::span<uint64_t> keys) const;
  // Decodes like decode() and min-combines into `keys` instead of overwriting: the CPU combine,
  // which for sparse touches only the covered pixels.
  void decode_combine(std::span<const std::byte> bytes, std::span<uint64_t> keys) const;
  // The largest encode() result for `pixels` keys (receive buffers are sized by it).
  size_t max_encoded_bytes(size_t pixels) const;

 private:
  Codec codec_;
  DepthRange range_;
};

}  // namespace vki::composite
