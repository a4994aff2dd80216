#include "insitu/config.hpp"

#include <cmath>
#include <cstring>

#include "insitu/api_error.hpp"

namespace vki::insitu {
namespace {

#define VKI_CONFIG_REQUIRE(cond, ...) VKI_REQUIRE(cond, UsageError, __VA_ARGS__)

// Enum fields are read as the int the caller stored: a C caller may store any int there, which
// C++ must not load as the enum type.
template <class Enum, size_t N>
const char* checked_name(const char* key, const Enum& field,
                         const std::array<const char*, N>& names) {
  static_assert(sizeof(Enum) == sizeof(int));
  int value = 0;
  std::memcpy(&value, &field, sizeof value);
  VKI_CONFIG_REQUIRE(value >= 0 && size_t(value) < N, "'" << key << "' has no value " << value
                                                          << " (expected 0.." << N - 1 << ": "
                                                          << alternatives(names) << ")");
  return names[size_t(value)];
}

glm::dvec3 finite_triple(const char* key, const double (&v)[3]) {
  for (double x : v)
    VKI_CONFIG_REQUIRE(std::isfinite(x), "'" << key << "' must hold finite numbers");
  return {v[0], v[1], v[2]};
}

uint32_t rgba(const uint8_t (&rgb)[3]) {
  return 0xff000000u | uint32_t{rgb[2]} << 16 | uint32_t{rgb[1]} << 8 | rgb[0];
}

// A fixed-size text field must hold its terminator, or it was never a string.
std::string text_field(const char* key, const char* field, size_t capacity) {
  size_t length = strnlen(field, capacity);
  VKI_CONFIG_REQUIRE(length < capacity,
                     "'" << key << "' is not terminated within its " << capacity << " bytes");
  return std::string(field, length);
}

}  // namespace

std::string alternatives(std::span<const char* const> names) {
  std::string out;
  for (const char* name : names) {
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

Settings check_config(const vki_config& c) {
  Settings s;
  VKI_CONFIG_REQUIRE(
      c.width >= 1 && c.width <= 65536 && c.height >= 1 && c.height <= 65536,
      "'image_size' must be 1..65536 in each direction, got " << c.width << "x" << c.height);
  s.width = c.width;
  s.height = c.height;
  VKI_CONFIG_REQUIRE(std::isfinite(c.fov_deg) && c.fov_deg > 0 && c.fov_deg < 180,
                     "'fov' must be between 0 and 180 degrees, got " << c.fov_deg);
  s.camera.fov_y_deg = c.fov_deg;
  const std::string view = checked_name("view", c.view, kViewNames);
  if (view == "camera") {
    s.camera.eye = finite_triple("camera.eye", c.camera_eye);
    s.camera.target = finite_triple("camera.target", c.camera_target);
    s.camera.up = finite_triple("camera.up", c.camera_up);
    try {
      camera_basis(s.camera, s.width, s.height);
    } catch (const UsageError& e) {
      throw UsageError(std::string("'camera': ") + e.what());
    }
  } else {
    s.auto_view = parse_view(view);
  }
  s.style.shading = parse_shading(checked_name("shading", c.shading, kShadingNames));
  const std::string color_by = checked_name("color_by", c.color_by, kColorByNames);
  s.color_auto = color_by == "auto";
  if (!s.color_auto) s.style.color_by = parse_color_by(color_by, Particles{});
  s.style.uniform_rgba = rgba(c.color);
  s.style.background_rgba = rgba(c.background);
  if (c.fixed_scalar_range) {
    const double lo = c.scalar_range[0], hi = c.scalar_range[1];
    VKI_CONFIG_REQUIRE(std::isfinite(lo) && std::isfinite(hi) && lo < hi,
                       "'scalar_range' must be finite with lo < hi, got " << lo << "," << hi);
    s.style.scalar_range = std::pair{lo, hi};
  }
  s.sort_last.composite.strategy =
      composite::parse_strategy(checked_name("strategy", c.strategy, kStrategyNames));
  s.sort_last.composite.codec = composite::parse_codec(checked_name("codec", c.codec, kCodecNames));
  const std::string pipeline = checked_name("pipeline", c.pipeline, kPipelineNames);
#ifndef VKINSITU_HAVE_CUDA
  if (pipeline == "ggg")
    throw ApiError(VKI_ERROR_UNSUPPORTED,
                   "'pipeline' ggg combines with CUDA, and this build has no CUDA "
                   "(VKINSITU_CUDA=OFF); use gcg or gcc");
#endif
  s.cuda_combine = pipeline == "ggg";
  s.sort_last.backend =
      pipeline == "gcc" ? composite::CombineBackend::Cpu : composite::CombineBackend::Vulkan;
  s.output = OutputPattern(text_field("output", c.output, sizeof c.output));
  VKI_CONFIG_REQUIRE(c.every >= 1, "'every' must be at least 1, got " << c.every);
  s.every = c.every;
  s.device.device = text_field("device", c.device, sizeof c.device);
  VKI_CONFIG_REQUIRE(!s.device.device.empty(), "'device' must not be empty (use \"auto\")");
  s.device.validation = c.validation != 0;
  s.write_in_background = c.write_in_background != 0;
  return s;
}

}  // namespace vki::insitu
