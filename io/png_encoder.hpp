// An 8-bit RGBA PNG encoder that deflates bands of rows on several threads. A frame of a large
// simulation is encoded every few steps, and one thread running zlib over 64 MiB takes longer
// than the steps themselves: bands restart the deflate dictionary (a slightly larger file) but
// scale with the cores. Rows use the Up filter; the zlib stream is one stream, the bands joined
// by sync flushes and their checksums combined, so any PNG reader decodes it.
#pragma once

#include <cstdint>
#include <vector>

namespace vki {

// Rows of raw (filtered) image data per band: about 1 MiB, so a 1024x1024 frame spreads over
// four threads and the dictionary restarts cost little.
constexpr uint64_t kPngBandBytes = uint64_t{1} << 20;

// The whole PNG file of a width x height image (row-major, row 0 at the top, no row padding).
// Throws UsageError for an empty image or one larger than PNG allows.
std::vector<std::uint8_t> encode_png_rgba8(const std::uint8_t* rgba, std::uint32_t width,
                                           std::uint32_t height);

}  // namespace vki
