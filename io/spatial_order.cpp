#include "io/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vki {
namespace {

// Spreads the low 21 bits of v so that two zero bits follow each.
uint64_t spread_bits(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

}  // namespace

void sort_morton(Particles& particles) {
  const size_t n = particles.size();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const Sphere& s : particles.spheres) {
    if (!drawable(s)) continue;
    const double c[3] = {s.x, s.y, s.z};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  std::vector<uint64_t> code(n);
  for (size_t i = 0; i < n; ++i) {
    const Sphere& s = particles.spheres[i];
    if (!drawable(s)) {
      code[i] = UINT64_MAX;
      continue;
    }
    const double c[3] = {s.x, s.y, s.z};
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      double extent = hi[a] - lo[a];
      double unit = extent > 0 ? (c[a] - lo[a]) / extent : 0.0;
      key |= spread_bits(static_cast<uint64_t>(std::clamp(unit, 0.0, 1.0) * 2097151.0)) << a;
    }
    code[i] = key;
  }
  std::vector<uint32_t> order(n);  // order[i]: the old position of the new i-th particle
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
  Particles sorted;
  sorted.spheres.reserve(n);
  sorted.global_index.reserve(n);
  if (particles.has_scalar()) sorted.scalar.reserve(n);
  for (uint32_t old : order) {
    sorted.spheres.push_back(particles.spheres[old]);
    sorted.global_index.push_back(particles.global_index.empty() ? old
                                                                 : particles.global_index[old]);
    if (particles.has_scalar()) sorted.scalar.push_back(particles.scalar[old]);
  }
  particles.spheres = std::move(sorted.spheres);
  particles.scalar = std::move(sorted.scalar);
  particles.global_index = std::move(sorted.global_index);
}

}  // namespace vki
