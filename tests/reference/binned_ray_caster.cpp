#include "tests/reference/binned_ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

#include "tests/reference/ray_geometry.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

struct PixelBox {
  uint32_t i0, j0, i1, j1;  // inclusive; empty when i0 > i1 or j0 > j1
};

// Image-plane slopes (x/z) of the two tangents from the eye to the disk of radius r at (u, z),
// z > r: the projection of the sphere onto one axis. Both denominators are positive when z > r.
std::pair<double, double> tangent_slopes(double u, double z, double r) {
  double t = std::sqrt(std::max(u * u + z * z - r * r, 0.0));
  return {(u * t - r * z) / (z * t + u * r), (u * t + r * z) / (z * t - u * r)};
}

// Pixels whose center ray can enter the sphere (c, r): its projection widened by a pixel on each
// side, far more than double rounding can move a silhouette. A sphere reaching the eye plane
// (c.z <= r) has an unbounded projection and gets the whole image.
PixelBox pixel_box(const glm::dvec3& c, double r, const CameraBasis& basis, uint32_t w,
                   uint32_t h) {
  if (c.z <= r) return {0, 0, w - 1, h - 1};
  auto [x_lo, x_hi] = tangent_slopes(c.x, c.z, r);
  auto [y_lo, y_hi] = tangent_slopes(c.y, c.z, r);
  // Pixel center i sits at slope (2 (i + 0.5) / w - 1) tan_x; row j at (1 - 2 (j + 0.5) / h) tan_y.
  auto column = [&](double slope) { return (slope / basis.tan_x + 1) * 0.5 * w - 0.5; };
  auto row = [&](double slope) { return (1 - slope / basis.tan_y) * 0.5 * h - 0.5; };
  auto first = [](double v, uint32_t n) { return std::clamp(std::ceil(v - 1), 0.0, double(n)); };
  auto last = [](double v, uint32_t n) { return std::clamp(std::floor(v + 1), -1.0, n - 1.0); };
  double i0 = first(column(x_lo), w), i1 = last(column(x_hi), w);
  double j0 = first(row(y_hi), h), j1 = last(row(y_lo), h);
  if (i0 > i1 || j0 > j1) return {1, 1, 0, 0};
  return {uint32_t(i0), uint32_t(j0), uint32_t(i1), uint32_t(j1)};
}

}  // namespace

ReferenceImage binned_reference_render(const Particles& particles, const FrameRequest& request) {
  VKI_REQUIRE(request.quality == Quality::Exact, UsageError,
              "binned_reference_render: only exact quality is a reference (fast quality is "
              "measured against it)");
  const uint32_t w = request.width, h = request.height;
  const CameraBasis basis = camera_basis(request.camera, w, h);
  const RenderStyle& style = request.style;
  ReferenceImage image;
  image.width = w;
  image.height = h;
  const size_t pixels = size_t{w} * h;
  image.ids.assign(pixels, -1);
  image.depth.assign(pixels, std::numeric_limits<double>::infinity());
  image.rgba.assign(pixels, style.background_rgba);
  image.clearance.assign(pixels, 1.0);

  std::vector<glm::dvec3> centers(particles.size());
  for (size_t k = 0; k < particles.size(); ++k) {
    const Sphere& s = particles.spheres[k];
    glm::dvec3 rel = glm::dvec3(s.x, s.y, s.z) - request.camera.eye;
    centers[k] = {glm::dot(rel, basis.right), glm::dot(rel, basis.up),
                  glm::dot(rel, basis.forward)};
    if (!drawable(s)) continue;
    PixelBox box = pixel_box(centers[k], s.radius, basis, w, h);
    for (uint32_t j = box.j0; j <= box.j1 && box.i0 <= box.i1; ++j) {
      for (uint32_t i = box.i0; i <= box.i1; ++i) {
        size_t p = size_t{j} * w + i;
        double t = entry_distance(pixel_ray(basis, i, j, w, h), centers[k], s.radius);
        if (t > 0 && t < image.depth[p]) {  // strict: on a tie the smaller index stays
          image.depth[p] = t;
          image.ids[p] = static_cast<int64_t>(k);
        }
      }
    }
  }

  auto [lo, hi] = scalar_range(style, particles);
  for (uint32_t j = 0; j < h; ++j) {
    for (uint32_t i = 0; i < w; ++i) {
      size_t p = size_t{j} * w + i;
      if (image.ids[p] < 0) continue;
      size_t k = static_cast<size_t>(image.ids[p]);
      const glm::dvec3 d = pixel_ray(basis, i, j, w, h);
      const glm::dvec3& c = centers[k];
      const double r = particles.spheres[k].radius;
      image.clearance[p] = clearance(d, c, r);
      image.rgba[p] =
          reference_color(particles, style, {lo, hi}, k, c, r, image.depth[p], d, false);
    }
  }
  return image;
}

}  // namespace vki::test
