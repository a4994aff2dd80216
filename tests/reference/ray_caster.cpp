#include "tests/reference/ray_caster.hpp"

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "tests/reference/ray_geometry.hpp"

namespace vki::test {
namespace {

struct CameraSpaceSphere {
  glm::dvec3 c;
  double r;
  bool valid;
  bool splat;  // fast quality: drawn as one pixel at its projected center
};

}  // namespace

ReferenceImage reference_render(const Particles& particles, const FrameRequest& request) {
  const CameraBasis basis = camera_basis(request.camera, request.width, request.height);
  std::vector<CameraSpaceSphere> spheres;
  spheres.reserve(particles.size());
  for (const Sphere& s : particles.spheres) {
    glm::dvec3 rel = glm::dvec3(s.x, s.y, s.z) - request.camera.eye;
    bool valid = drawable(s);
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
  for (uint32_t j = 0; j < request.height; ++j) {
    for (uint32_t i = 0; i < request.width; ++i) {
      glm::dvec3 d = pixel_ray(basis, i, j, request.width, request.height);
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
      image.clearance[p] = clearance(d, spheres[k].c, spheres[k].r);
      image.rgba[p] = reference_color(particles, style, {lo, hi}, k, spheres[k].c, spheres[k].r,
                                      image.depth[p], d, false);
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
    image.rgba[p] = reference_color(particles, style, {lo, hi}, k, c, spheres[k].r, t, c / t, true);
  }
  return image;
}

}  // namespace vki::test
