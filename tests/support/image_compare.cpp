#include "tests/support/image_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "io/png_writer.hpp"

namespace vki::test {

Comparison compare(const Frame& frame, const ReferenceImage& reference) {
  Comparison c;
  c.pixels = reference.ids.size();
  size_t mismatched = 0;
  for (size_t p = 0; p < c.pixels; ++p) {
    if (frame.ids[p] != reference.ids[p]) {
      ++mismatched;
      continue;
    }
    if (reference.ids[p] < 0) continue;
    if (!frame.depth.empty()) {
      double error = std::abs(frame.depth[p] - reference.depth[p]) / reference.depth[p];
      c.max_relative_depth_error = std::max(c.max_relative_depth_error, error);
    }
    if (!frame.rgba.empty())
      for (int ch = 0; ch < 3; ++ch) {
        int a = (frame.rgba[p] >> (8 * ch)) & 255, b = (reference.rgba[p] >> (8 * ch)) & 255;
        c.rgb_max_abs_error = std::max(c.rgb_max_abs_error, double(std::abs(a - b)));
      }
  }
  c.id_mismatch_fraction = c.pixels ? double(mismatched) / c.pixels : 0;
  return c;
}

std::string write_failure_images(const std::string& name, const Frame& frame,
                                 const ReferenceImage& reference) {
  const char* env = std::getenv("VKINSITU_TEST_OUTPUT");
  std::filesystem::path dir = env ? env : "test_output";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& suffix, const std::vector<uint32_t>& rgba) {
    write_png_rgba8((dir / (name + suffix)).string(), reinterpret_cast<const uint8_t*>(rgba.data()),
                    reference.width, reference.height);
  };
  std::vector<uint32_t> diff(reference.ids.size());
  for (size_t p = 0; p < diff.size(); ++p)
    diff[p] = frame.ids[p] != reference.ids[p] ? 0xff0000ffu : 0xff202020u;
  if (!frame.rgba.empty()) write("_actual.png", frame.rgba);
  write("_expected.png", reference.rgba);
  write("_diff.png", diff);
  return dir.string();
}

}  // namespace vki::test
