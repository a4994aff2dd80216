#include "tests/reference/ray_caster.hpp"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "shaders/common/shading.glsl"

namespace vki::test {
namespace {

struct CameraSpaceSphere {
  glm::dvec3 c;
  double r;
  bool valid;
  bool splat;  // fast quality: drawn as one pixel at its projected center
};

// Entry distance of the unit ray d into sphere (c, r), or -1: same contract as the shader's
// ray_sphere_entry, evaluated in double precision.
double entry_distance(const glm::dvec3& d, const glm::dvec3& c, double r) {
  double b = glm::dot(c, d);
  glm::dvec3 perpendicular = c - b * d;
  double disc = r * r - glm::dot(perpendicular, perpendicular);
  double len = glm::length(c);
  double outside = (len - r) * (len + r);
  if (disc < 0 || b <= 0 || outside <= 0) return -1;
  return outside / (b + std::sqrt(disc));
}

}  // namespace

ReferenceImage reference_render(const Particles& particles, const FrameRequest& request) {
  const CameraBasis basis = camera_basis(request.camera, request.width, request.height);
  std::vector<CameraSpaceSphere> spheres;
  spheres.reserve(particles.size());
  for (const Sphere& s : particles.spheres) {
    glm::dvec3 rel = glm::dvec3(s.x, s.y, s.z) - request.camera.eye;
    bool valid = std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) &&
                 std::isfinite(s.radius) && s.radius > 0;
    glm::dvec3 c{glm::dot(rel, basis.right), glm::dot(rel, basis.up), glm::dot(rel, basis.forward)};
    bool splat = valid && request.quality == Quality::Fast && c.z > s.radius &&
                 s.radius * request.height / (2 * basis.tan_y) < request.splat_below_px * c.z;
    spheres.push_back({c, s.radius, valid, splat});
  }
  auto [lo, hi] = scalar_range(request.style, particles);
  const RenderStyle& style = request.style;

  ReferenceImage image;
  image.width = request.width;
  image.height = request.height;
  const size_t pixels = size_t{request.width} * request.height;
  image.ids.assign(pixels, -1);
  image.depth.assign(pixels, std::numeric_limits<double>::infinity());
  image.rgba.assign(pixels, style.background_rgba);
  image.clearance.assign(pixels, 1.0);
  auto shade_pixel = [&](size_t p, size_t k, const glm::dvec3& d, const glm::dvec3& normal) {
    float scalar = particles.has_scalar() ? static_cast<float>(particles.scalar[k]) : 0.0f;
    glm::vec3 base = glsl::base_color(static_cast<uint32_t>(style.color_by), style.uniform_rgba,
                                      static_cast<uint32_t>(k), scalar, static_cast<float>(lo),
                                      hi > lo ? static_cast<float>(1.0 / (hi - lo)) : 0.0f);
    image.rgba[p] = glsl::pack_rgba8(
        glsl::shade(static_cast<uint32_t>(style.shading), base, glm::vec3(normal), glm::vec3(d)));
  };
  for (uint32_t j = 0; j < request.height; ++j) {
    for (uint32_t i = 0; i < request.width; ++i) {
      double ndc_x = 2.0 * (i + 0.5) / request.width - 1.0;
      double ndc_y = 1.0 - 2.0 * (j + 0.5) / request.height;
      glm::dvec3 d = glm::normalize(glm::dvec3(ndc_x * basis.tan_x, ndc_y * basis.tan_y, 1.0));
      size_t p = size_t{j} * request.width + i;
      for (size_t k = 0; k < spheres.size(); ++k) {
        if (!spheres[k].valid || spheres[k].splat) continue;
        double t = entry_distance(d, spheres[k].c, spheres[k].r);
        if (t > 0 && t < image.depth[p]) {  // strict: on a tie the smaller index stays
          image.depth[p] = t;
          image.ids[p] = static_cast<int64_t>(k);
        }
      }
      if (image.ids[p] < 0) continue;
      size_t k = static_cast<size_t>(image.ids[p]);
      const glm::dvec3 perpendicular = spheres[k].c - glm::dot(spheres[k].c, d) * d;
      image.clearance[p] = std::sqrt(std::max(
          0.0, 1.0 - glm::dot(perpendicular, perpendicular) / (spheres[k].r * spheres[k].r)));
      glm::dvec3 normal =
          glsl::normal_resolvable(float(spheres[k].r), float(glm::length(spheres[k].c)))
              ? glm::normalize(image.depth[p] * d - spheres[k].c)
              : -d;
      shade_pixel(p, k, d, normal);
    }
  }
  // Splats, in index order so that on equal depths the smaller index stays.
  for (size_t k = 0; k < spheres.size(); ++k) {
    if (!spheres[k].splat) continue;
    const glm::dvec3& c = spheres[k].c;
    double x = (c.x / (c.z * basis.tan_x) + 1) * 0.5 * request.width;
    double y = (1 - c.y / (c.z * basis.tan_y)) * 0.5 * request.height;
    if (!(x >= 0 && x < request.width && y >= 0 && y < request.height)) continue;
    size_t p = size_t(y) * request.width + size_t(x);
    double t = glm::length(c);
    if (!(t < image.depth[p])) continue;
    image.depth[p] = t;
    image.ids[p] = static_cast<int64_t>(k);
    image.clearance[p] = 1.0;
    glm::dvec3 d = c / t;
    shade_pixel(p, k, d, -d);
  }
  return image;
}

}  // namespace vki::test
