#include "dem/initial_condition.hpp"

#include <cmath>
#include <cstdint>

#include "util/error.hpp"

namespace vki::dem {
namespace {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  // Uniform in [0, 1).
  double uniform() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t state_;
};

// Centres per row along one axis of length `extent`, `spacing` apart, clear of the walls.
uint64_t sites_along(double extent, double max_radius, double spacing) {
  return static_cast<uint64_t>(std::floor((extent - 2.0 * max_radius) / spacing)) + 1;
}

}  // namespace

std::vector<InitialParticle> jittered_lattice(const DemConfig& config) {
  const DerivedParameters p = derive(config);
  // A 5% gap between neighbours leaves room for jitter without initial overlaps.
  const double spacing = 2.1 * p.max_radius;
  const double jitter = 0.5 * (spacing - 2.0 * p.max_radius);
  const uint64_t nx = sites_along(config.box[0], p.max_radius, spacing);
  const uint64_t ny = sites_along(config.box[1], p.max_radius, spacing);
  const uint64_t per_layer = nx * ny;
  const uint64_t layers = (config.particle_count + per_layer - 1) / per_layer;
  const double top = p.max_radius + jitter + (layers > 0 ? layers - 1 : 0) * spacing;
  VKI_REQUIRE(top + p.max_radius + jitter <= config.box[2], UsageError,
              "dem: " << config.particle_count << " particles need " << layers
                      << " lattice layers (" << top + p.max_radius + jitter << " m) but box[2] is "
                      << config.box[2] << " m; enlarge the box");
  // Centre the lattice horizontally.
  const double x0 = 0.5 * (config.box[0] - (nx - 1) * spacing);
  const double y0 = 0.5 * (config.box[1] - (ny - 1) * spacing);
  const double z0 = p.max_radius + jitter;

  SplitMix64 random(config.seed);
  std::vector<InitialParticle> particles;
  particles.reserve(config.particle_count);
  for (uint64_t n = 0; n < config.particle_count; ++n) {
    const uint64_t layer = n / per_layer, row = (n % per_layer) / nx, column = n % nx;
    InitialParticle q{};
    q.x = x0 + column * spacing + random.uniform(-jitter, jitter);
    q.y = y0 + row * spacing + random.uniform(-jitter, jitter);
    q.z = z0 + layer * spacing + random.uniform(-jitter, jitter);
    q.radius = random.uniform(p.min_radius, p.max_radius);
    particles.push_back(q);
  }
  return particles;
}

}  // namespace vki::dem
