// The reference renderer the tests trust: a brute-force CPU ray caster in double precision.
// Every pixel's center ray is intersected with every sphere (no bounding boxes, no culling
// shortcuts), the nearest entry in front of the eye wins, ties go to the smaller index. Colours
// use the same shading formulas as the shaders (shaders/common/shading.glsl compiled as C++).
// With fast quality, the spheres the splat rule picks (style.hpp, evaluated in double) are one
// pixel at their projected center instead.
#pragma once

#include <cstdint>
#include <vector>

#include "io/particles.hpp"
#include "render/frame.hpp"

namespace vki::test {

struct ReferenceImage {
  uint32_t width = 0, height = 0;
  std::vector<int64_t> ids;   // -1 for background
  std::vector<double> depth;  // +inf for background
  std::vector<uint32_t> rgba;
  // sqrt(disc) / r of the visible hit: 1 where the ray meets the sphere head-on, near 0 where it
  // grazes the silhouette (and the entry distance is ill-conditioned in float32); 1 on background.
  std::vector<double> clearance;
};

ReferenceImage reference_render(const Particles& particles, const FrameRequest& request);

}  // namespace vki::test
