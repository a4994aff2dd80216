#include "render/style.hpp"

#include <algorithm>
#include <cmath>

#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki {

Quality parse_quality(const std::string& text) {
  if (text == "exact") return Quality::Exact;
  if (text == "fast") return Quality::Fast;
  throw UsageError("--quality: expected exact or fast, got '" + text + "'");
}

Shading parse_shading(const std::string& text) {
  if (text == "flat") return Shading::Flat;
  if (text == "lambert") return Shading::Lambert;
  if (text == "phong") return Shading::Phong;
  throw UsageError("--shading: expected flat, lambert or phong, got '" + text + "'");
}

ColorBy parse_color_by(const std::string& text, const Particles& particles) {
  if (text == "auto") return particles.has_scalar() ? ColorBy::Scalar : ColorBy::Uniform;
  if (text == "uniform") return ColorBy::Uniform;
  if (text == "id") return ColorBy::Id;
  if (text == "scalar") {
    // An empty share (a rank with nothing) has no scalars to show, and needs none.
    VKI_REQUIRE(particles.has_scalar() || particles.size() == 0, UsageError,
                "--color-by scalar: " << particles.source << " has no scalar column");
    return ColorBy::Scalar;
  }
  throw UsageError("--color-by: expected auto, uniform, id or scalar, got '" + text + "'");
}

uint32_t parse_rgb(const std::string& text, const std::string& what) {
  std::vector<std::string_view> parts = split(text, ',');
  VKI_REQUIRE(parts.size() == 3, UsageError,
              what << ": expected r,g,b with integers 0..255, got '" << text << "'");
  uint32_t rgba = 0xff000000u;
  for (int i = 0; i < 3; ++i) {
    uint64_t v = parse_u64(parts[i], what);
    VKI_REQUIRE(v <= 255, UsageError, what << ": components must be 0..255, got " << v);
    rgba |= static_cast<uint32_t>(v) << (8 * i);
  }
  return rgba;
}

std::pair<double, double> parse_range(const std::string& text, const std::string& what) {
  std::vector<std::string_view> parts = split(text, ',');
  VKI_REQUIRE(parts.size() == 2, UsageError, what << ": expected lo,hi, got '" << text << "'");
  double lo = parse_double(parts[0], what), hi = parse_double(parts[1], what);
  VKI_REQUIRE(std::isfinite(lo) && std::isfinite(hi) && lo < hi, UsageError,
              what << ": expected finite lo < hi, got '" << text << "'");
  return {lo, hi};
}

std::pair<double, double> finite_range(const std::vector<double>& values) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    // A select, not a skip: GCC 12 spills the skipping loop's lo, hi to the stack (6x slower).
    const bool finite = std::isfinite(v);
    lo = std::min(lo, finite ? v : INFINITY);
    hi = std::max(hi, finite ? v : -INFINITY);
  }
  return {lo, hi};
}

std::pair<double, double> scalar_range(const RenderStyle& style, const Particles& particles) {
  if (style.scalar_range) return *style.scalar_range;
  const std::pair<double, double> r = finite_range(particles.scalar);
  return r.first <= r.second ? r : std::pair{0.0, 1.0};
}

}  // namespace vki
