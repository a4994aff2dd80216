#include "io/sphere_extent.hpp"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>

#include "util/parallel.hpp"

namespace vki {
namespace {

SphereExtent extent_of(const Sphere* begin, const Sphere* end) {
  // Locals, not the result's fields: the result is returned through memory that may alias the
  // spheres, so accumulating there stores and reloads it every sphere (1.6x slower with GCC 12).
  // Infinite starts instead of a first-sphere branch keep it a plain min/max pass.
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  double largest = 0, radius_sum = 0;
  uint64_t count = 0;
  for (const Sphere* s = begin; s != end; ++s) {
    if (!drawable(*s)) continue;
    const glm::dvec3 c(s->x, s->y, s->z);
    lo = glm::min(lo, c - s->radius);
    hi = glm::max(hi, c + s->radius);
    largest = std::max({largest, std::abs(s->x), std::abs(s->y), std::abs(s->z)});
    radius_sum += s->radius;
    ++count;
  }
  return {lo, hi, largest, radius_sum, count};
}

}  // namespace

SphereExtent sphere_extent(const std::vector<Sphere>& spheres) {
  // Pieces of a fixed size on every core, merged in order: the radius sum does not depend on
  // how many cores there are.
  constexpr uint64_t kPiece = uint64_t{1} << 16;
  const uint64_t pieces = (spheres.size() + kPiece - 1) / kPiece;
  std::vector<SphereExtent> parts(pieces);
  parallel_for(
      pieces,
      [&](uint64_t begin, uint64_t end) {
        for (uint64_t p = begin; p < end; ++p)
          parts[p] = extent_of(spheres.data() + p * kPiece,
                               spheres.data() + std::min(spheres.size(), (p + 1) * kPiece));
      },
      1);
  SphereExtent all;
  for (const SphereExtent& part : parts) {
    all.lo = glm::min(all.lo, part.lo);
    all.hi = glm::max(all.hi, part.hi);
    all.largest_coordinate = std::max(all.largest_coordinate, part.largest_coordinate);
    all.radius_sum += part.radius_sum;
    all.drawable += part.drawable;
  }
  return all;
}

}  // namespace vki
