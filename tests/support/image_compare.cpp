#include "tests/support/image_compare.hpp"

#include <gtest/gtest.h>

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
      if (reference.clearance[p] < kGrazing) {
        ++c.grazing_pixels;
        c.max_relative_depth_error_grazing = std::max(c.max_relative_depth_error_grazing, error);
      } else {
        c.max_relative_depth_error = std::max(c.max_relative_depth_error, error);
      }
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

FrameRequest full_request(const Particles& particles, uint32_t width, uint32_t height, View view) {
  FrameRequest r;
  r.width = width;
  r.height = height;
  r.camera = fit_view(view, particle_bounds(particles), width, height);
  r.want_rgba = r.want_depth = r.want_ids = true;
  return r;
}

Comparison expect_matches_reference(const std::string& name, const Frame& frame,
                                    const Particles& particles, const FrameRequest& request) {
  ReferenceImage reference = reference_render(particles, request);
  Comparison c = compare(frame, reference);
  std::printf(
      "%s: %zu pixels, id mismatch %.5f%%, max relative depth error %.3g (%zu grazing pixels: "
      "%.3g), rgb max %g\n",
      name.c_str(), c.pixels, 100 * c.id_mismatch_fraction, c.max_relative_depth_error,
      c.grazing_pixels, c.max_relative_depth_error_grazing, c.rgb_max_abs_error);
  bool ok = c.id_mismatch_fraction < 1e-3 && c.max_relative_depth_error < 1e-5 &&
            c.max_relative_depth_error_grazing < 1e-4 && c.rgb_max_abs_error <= 2;
  EXPECT_LT(c.id_mismatch_fraction, 1e-3) << name;
  EXPECT_LT(c.max_relative_depth_error, 1e-5) << name;
  EXPECT_LT(c.max_relative_depth_error_grazing, 1e-4) << name << " (grazing pixels)";
  EXPECT_LE(c.rgb_max_abs_error, 2) << name
                                    << " (shading formulas are shared; only float "
                                       "rounding may differ)";
  if (!ok) ADD_FAILURE() << "images written to " << write_failure_images(name, frame, reference);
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

void expect_same_frame(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.counts.skipped, b.counts.skipped);
  EXPECT_EQ(a.counts.culled, b.counts.culled);
  EXPECT_EQ(a.counts.large, b.counts.large);
}

}  // namespace vki::test
