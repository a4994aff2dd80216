// The double-precision ray geometry and shading both reference ray casters share (brute force in
// ray_caster.cpp, binned in binned_ray_caster.cpp), so they intersect bit-identical rays with the
// same arithmetic. Deliberately independent of the shaders' float32 geometry; the shading formulas
// are the shaders' own (shaders/common/shading.glsl compiled as C++).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>

#include "io/particles.hpp"
#include "render/camera.hpp"
#include "render/style.hpp"
#include "shaders/common/shading.glsl"

namespace vki::test {

// The unit ray through the center of pixel (i, j) of a w x h image, in camera space.
inline glm::dvec3 pixel_ray(const CameraBasis& basis, uint32_t i, uint32_t j, uint32_t w,
                            uint32_t h) {
  double ndc_x = 2.0 * (i + 0.5) / w - 1.0;
  double ndc_y = 1.0 - 2.0 * (j + 0.5) / h;
  return glm::normalize(glm::dvec3(ndc_x * basis.tan_x, ndc_y * basis.tan_y, 1.0));
}

// Entry distance of the unit ray d into sphere (c, r), or -1: the shader's ray_sphere_entry
// contract, evaluated in double precision.
inline double entry_distance(const glm::dvec3& d, const glm::dvec3& c, double r) {
  double b = glm::dot(c, d);
  glm::dvec3 perpendicular = c - b * d;
  double disc = r * r - glm::dot(perpendicular, perpendicular);
  double len = glm::length(c);
  double outside = (len - r) * (len + r);
  if (disc < 0 || b <= 0 || outside <= 0) return -1;
  return outside / (b + std::sqrt(disc));
}

// sqrt(disc) / r of the ray d through sphere (c, r): 1 head-on, near 0 at the silhouette.
inline double clearance(const glm::dvec3& d, const glm::dvec3& c, double r) {
  const glm::dvec3 perpendicular = c - glm::dot(c, d) * d;
  return std::sqrt(std::max(0.0, 1.0 - glm::dot(perpendicular, perpendicular) / (r * r)));
}

// The RGBA8 colour of particle k seen at distance t along d (splats face the eye).
inline uint32_t reference_color(const Particles& particles, const RenderStyle& style,
                                std::pair<double, double> range, size_t k, const glm::dvec3& c,
                                double r, double t, const glm::dvec3& d, bool splat) {
  auto [lo, hi] = range;
  float scalar = particles.has_scalar() ? static_cast<float>(particles.scalar[k]) : 0.0f;
  glm::vec3 base = glsl::base_color(static_cast<uint32_t>(style.color_by), style.uniform_rgba,
                                    static_cast<uint32_t>(k), scalar, static_cast<float>(lo),
                                    hi > lo ? static_cast<float>(1.0 / (hi - lo)) : 0.0f);
  glm::dvec3 normal = !splat && glsl::normal_resolvable(float(r), float(glm::length(c)))
                          ? glm::normalize(t * d - c)
                          : -d;
  return glsl::pack_rgba8(
      glsl::shade(static_cast<uint32_t>(style.shading), base, glm::vec3(normal), glm::vec3(d)));
}

}  // namespace vki::test
