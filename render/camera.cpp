#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki {
namespace {

glm::dvec3 to_vec(const Triple& t) { return {t.x, t.y, t.z}; }

double half_fov_rad(double fov_y_deg) { return fov_y_deg * std::numbers::pi / 360.0; }

}  // namespace

CameraBasis camera_basis(const Camera& camera, uint32_t width, uint32_t height) {
  VKI_REQUIRE(camera.fov_y_deg > 0 && camera.fov_y_deg < 180, UsageError,
              "--camera: fov must be between 0 and 180 degrees, got " << camera.fov_y_deg);
  glm::dvec3 view = camera.target - camera.eye;
  double distance = glm::length(view);
  VKI_REQUIRE(std::isfinite(distance), UsageError,
              "--camera: the distance from eye to target overflows double precision");
  VKI_REQUIRE(distance > 0, UsageError, "--camera: eye and target must differ");
  CameraBasis b;
  b.forward = view / distance;
  glm::dvec3 side = glm::cross(b.forward, camera.up);
  double side_length = glm::length(side);
  VKI_REQUIRE(side_length > 1e-12 * glm::length(camera.up) && side_length > 0, UsageError,
              "--camera: up must not be parallel to the view direction");
  b.right = side / side_length;
  b.up = glm::cross(b.right, b.forward);
  b.tan_y = std::tan(half_fov_rad(camera.fov_y_deg));
  b.tan_x = b.tan_y * static_cast<double>(width) / static_cast<double>(height);
  return b;
}

Bounds bounds_of(const SphereExtent& extent) {
  Bounds b;
  if (extent.drawable > 0) b = {extent.lo, extent.hi, false};
  return b;
}

Bounds particle_bounds(const Particles& particles) {
  return bounds_of(sphere_extent(particles.spheres));
}

Camera fit_view(View view, const Bounds& bounds, uint32_t width, uint32_t height,
                double fov_y_deg) {
  glm::dvec3 lo = bounds.empty ? glm::dvec3(0) : bounds.lo;
  glm::dvec3 hi = bounds.empty ? glm::dvec3(1) : bounds.hi;
  glm::dvec3 center = 0.5 * (lo + hi);
  double radius = 0.5 * glm::length(hi - lo);
  if (!(radius > 0)) radius = std::max(1.0, std::abs(center.x) + std::abs(center.y)) * 1e-3;

  Camera c;
  c.fov_y_deg = fov_y_deg;
  c.target = center;
  glm::dvec3 direction;  // from the target towards the eye
  switch (view) {
    case View::Iso:
      direction = glm::normalize(glm::dvec3(1, -1, 1));
      break;
    case View::Front:
      direction = {0, -1, 0};
      break;
    case View::Side:
      direction = {1, 0, 0};
      break;
    case View::Top:
      direction = {0, 0, 1};
      c.up = {0, 1, 0};
      break;
  }
  double half_y = half_fov_rad(fov_y_deg);
  double half_x = std::atan(std::tan(half_y) * width / height);
  double distance = 1.02 * radius / std::sin(std::min(half_x, half_y));
  c.eye = center + distance * direction;
  return c;
}

View parse_view(const std::string& text) {
  if (text == "iso") return View::Iso;
  if (text == "front") return View::Front;
  if (text == "top") return View::Top;
  if (text == "side") return View::Side;
  throw UsageError("--view: expected iso, front, top or side, got '" + text + "'");
}

Camera parse_camera(const std::string& spec, const Bounds& bounds) {
  Camera c;
  c.target = bounds.empty ? glm::dvec3(0.5) : 0.5 * (bounds.lo + bounds.hi);
  bool has_eye = false;
  for (std::string_view part : split(spec, ':')) {
    size_t eq = part.find('=');
    VKI_REQUIRE(eq != std::string_view::npos, UsageError,
                "--camera: expected key=value, got '" << part << "' (keys: eye, target, up, fov)");
    std::string_view key = part.substr(0, eq), value = part.substr(eq + 1);
    std::string what = "--camera " + std::string(key);
    if (key == "eye") {
      c.eye = to_vec(parse_triple(value, what));
      has_eye = true;
    } else if (key == "target") {
      c.target = to_vec(parse_triple(value, what));
    } else if (key == "up") {
      c.up = to_vec(parse_triple(value, what));
    } else if (key == "fov") {
      c.fov_y_deg = parse_double(value, what);
    } else {
      throw UsageError("--camera: unknown key '" + std::string(key) +
                       "' (keys: eye, target, up, fov)");
    }
  }
  VKI_REQUIRE(has_eye, UsageError, "--camera: eye=x,y,z is required");
  camera_basis(c, 1, 1);  // reject a degenerate camera now, naming the flag
  return c;
}

}  // namespace vki
