#include "composite/key_image.hpp"

#include <algorithm>

#include "util/error.hpp"

namespace vki::composite {

CpuKeyImage::CpuKeyImage(uint32_t width, uint32_t height, std::vector<uint64_t> keys)
    : width_(width), height_(height), keys_(std::move(keys)) {
  VKI_REQUIRE(keys_.size() == uint64_t{width} * height, Error,
              "key image of " << keys_.size() << " keys is not " << width << "x" << height);
}

std::span<uint64_t> CpuKeyImage::span(Region region) {
  VKI_REQUIRE(
      region.row_end <= height_, Error,
      "region rows " << region.row_begin << ".." << region.row_end << " outside " << height_);
  return std::span(keys_).subspan(uint64_t{region.row_begin} * width_, pixels(region));
}

void CpuKeyImage::read(Region region, std::span<uint64_t> out) {
  std::span<uint64_t> keys = span(region);
  VKI_REQUIRE(out.size() == keys.size(), Error, "read of a region into a span of another size");
  std::copy(keys.begin(), keys.end(), out.begin());
}

void CpuKeyImage::receive(Region region, std::span<const std::byte> message,
                          const PixelCodec& codec, ReceiveMode mode) {
  if (mode == ReceiveMode::Combine)
    codec.decode_combine(message, span(region));
  else
    codec.decode(message, span(region));
}

void CpuKeyImage::quantize(const PixelCodec& codec) { codec.quantize(keys_); }

DepthRange CpuKeyImage::depth_range() { return composite::depth_range(keys_); }

}  // namespace vki::composite
