#include "io/png_encoder.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <limits>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace vki {
namespace {

constexpr uint8_t kFilterUp = 2;
constexpr uint32_t kPngMaxDimension = uint32_t{1} << 31;  // exclusive (PNG spec, 11.2.2)

void put32(std::vector<uint8_t>& out, uint32_t v) {
  const uint8_t bytes[4] = {static_cast<uint8_t>(v >> 24), static_cast<uint8_t>(v >> 16),
                            static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
  out.insert(out.end(), bytes, bytes + 4);
}

void put_chunk(std::vector<uint8_t>& out, const char (&type)[5], const uint8_t* data,
               uint64_t size) {
  put32(out, static_cast<uint32_t>(size));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  put32(out, static_cast<uint32_t>(crc32_z(0, out.data() + start, out.size() - start)));
}

// deflateEnd on every way out, exceptions included.
struct Deflater {
  z_stream z{};
  Deflater() {
    VKI_REQUIRE(deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) == Z_OK,
                Error, "PNG: deflateInit2 failed");
  }
  ~Deflater() { deflateEnd(&z); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;
};

struct Band {
  std::vector<uint8_t> deflated;  // raw deflate, ending in a sync flush (or the final block)
  uLong adler = 0;                // Adler-32 of the band's filtered bytes
  uint64_t raw_bytes = 0;
};

Band deflate_band(const uint8_t* rgba, uint64_t stride, uint64_t row0, uint64_t row1, bool last) {
  Band band;
  band.raw_bytes = (stride + 1) * (row1 - row0);
  std::vector<uint8_t> filtered(band.raw_bytes);
  uint8_t* out = filtered.data();
  for (uint64_t r = row0; r < row1; ++r) {
    const uint8_t* row = rgba + r * stride;
    *out++ = kFilterUp;
    if (r == 0) {
      std::memcpy(out, row, stride);  // Up against the zero row above the image
    } else {
      const uint8_t* above = row - stride;
      for (uint64_t x = 0; x < stride; ++x) out[x] = static_cast<uint8_t>(row[x] - above[x]);
    }
    out += stride;
  }
  band.adler = adler32_z(adler32_z(0, nullptr, 0), filtered.data(), filtered.size());

  Deflater deflater;
  z_stream& z = deflater.z;
  band.deflated.resize(deflateBound(&z, filtered.size()) + 64);
  z.next_in = filtered.data();
  z.next_out = band.deflated.data();
  int status = Z_OK;
  uint64_t in_left = filtered.size();
  for (;;) {  // avail_in and avail_out are 32-bit: feed at most 1 GiB at a time
    const uInt feed = static_cast<uInt>(std::min<uint64_t>(in_left, uint64_t{1} << 30));
    z.avail_in = feed;
    const uint64_t out_used = static_cast<uint64_t>(z.next_out - band.deflated.data());
    if (band.deflated.size() - out_used < (uint64_t{1} << 16)) {
      band.deflated.resize(band.deflated.size() * 2);
      z.next_out = band.deflated.data() + out_used;
    }
    z.avail_out = static_cast<uInt>(
        std::min<uint64_t>(band.deflated.size() - out_used, std::numeric_limits<uInt>::max()));
    const bool all_fed = feed == in_left;
    status = deflate(&z, all_fed ? (last ? Z_FINISH : Z_SYNC_FLUSH) : Z_NO_FLUSH);
    in_left -= feed - z.avail_in;
    if (status == Z_STREAM_END) break;
    VKI_REQUIRE(status == Z_OK || status == Z_BUF_ERROR, Error, "PNG: deflate failed");
    if (all_fed && in_left == 0 && !last && z.avail_out != 0) break;  // flushed completely
  }
  band.deflated.resize(static_cast<uint64_t>(z.next_out - band.deflated.data()));
  return band;
}

}  // namespace

std::vector<std::uint8_t> encode_png_rgba8(const std::uint8_t* rgba, std::uint32_t width,
                                           std::uint32_t height) {
  VKI_REQUIRE(width > 0 && height > 0, UsageError,
              "cannot write an empty " << width << "x" << height << " PNG");
  VKI_REQUIRE(width < kPngMaxDimension && height < kPngMaxDimension, UsageError,
              "a " << width << "x" << height << " PNG is larger than PNG allows ("
                   << kPngMaxDimension - 1 << " pixels a side)");
  const uint64_t stride = uint64_t{width} * 4;
  const uint64_t rows_per_band = std::max<uint64_t>(1, kPngBandBytes / (stride + 1));
  const uint64_t band_count = (height + rows_per_band - 1) / rows_per_band;
  std::vector<Band> bands(band_count);
  std::vector<std::exception_ptr> errors(band_count);  // a throw must not leave its thread
  parallel_for(
      band_count,
      [&](uint64_t begin, uint64_t end) {
        for (uint64_t b = begin; b < end; ++b) {
          try {
            bands[b] = deflate_band(rgba, stride, b * rows_per_band,
                                    std::min<uint64_t>(height, (b + 1) * rows_per_band),
                                    b + 1 == band_count);
          } catch (...) {
            errors[b] = std::current_exception();
          }
        }
      },
      1);
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);

  // One zlib stream: header (deflate, 32 KiB window, fastest), the bands, the combined Adler-32.
  std::vector<uint8_t> stream = {0x78, 0x01};
  uLong adler = adler32_z(0, nullptr, 0);
  for (const Band& band : bands) {
    stream.insert(stream.end(), band.deflated.begin(), band.deflated.end());
    adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.raw_bytes));
  }
  put32(stream, static_cast<uint32_t>(adler));

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> header;
  put32(header, width);
  put32(header, height);
  header.insert(header.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, adaptive, no interlace
  put_chunk(png, "IHDR", header.data(), header.size());
  constexpr uint64_t kIdatBytes = uint64_t{1} << 30;  // chunk lengths must stay below 2^31
  for (uint64_t at = 0; at < stream.size(); at += kIdatBytes)
    put_chunk(png, "IDAT", stream.data() + at, std::min(kIdatBytes, stream.size() - at));
  put_chunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace vki
