#include "composite/scene_summary.hpp"

#include <cmath>
#include <cstdio>
#include <glm/common.hpp>

#include "util/error.hpp"

namespace vki::composite {

LocalSummary summarize_local(const Particles& mine) {
  LocalSummary s;
  s.count = mine.size();
  s.has_scalar = mine.has_scalar();
  // One pass over the spheres: this runs every frame of the in situ API.
  const SphereExtent extent = sphere_extent(mine.spheres);
  s.bounds = bounds_of(extent);
  s.float32 = float32_precision(extent, mine.input_was_float32);
  // A rank whose scalars are all NaN adds nothing to the range (not scalar_range's 0..1).
  s.scalar = finite_range(mine.scalar);
  return s;
}

SceneSummary agree_scene(Transport& transport, const LocalSummary& mine) {
  const Bounds& b = mine.bounds;
  const auto [lo, hi] = mine.scalar;
  const Float32Precision f32 = mine.float32.value_or(Float32Precision{});
  // 'vote': '-' abstains (no particles), '1' has a scalar, '0' has none. %a is exact.
  char text[512];
  std::snprintf(text, sizeof text, "%llu %c %d %a %a %a %a %a %a %a %a %d %a %a",
                (unsigned long long)mine.count,
                mine.count == 0 ? '-' : (mine.has_scalar ? '1' : '0'), b.empty ? 1 : 0, b.lo.x,
                b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z, lo, hi, mine.float32 ? 1 : 0,
                f32.largest_coordinate, f32.mean_radius);
  SceneSummary s;
  s.scalar = {INFINITY, -INFINITY};
  bool voted = false, all = true;
  const std::vector<std::string> ranks = transport.all_gather(text);
  for (size_t r = 0; r < ranks.size(); ++r) {
    unsigned long long count = 0;
    char vote = '-';
    int empty = 1, float32 = 0;
    Bounds rb;
    double rlo = 0, rhi = 0, largest = 0, mean_radius = 0;
    const int fields =
        std::sscanf(ranks[r].c_str(), "%llu %c %d %la %la %la %la %la %la %la %la %d %la %la",
                    &count, &vote, &empty, &rb.lo.x, &rb.lo.y, &rb.lo.z, &rb.hi.x, &rb.hi.y,
                    &rb.hi.z, &rlo, &rhi, &float32, &largest, &mean_radius);
    VKI_REQUIRE(fields == 14, Error, "malformed scene summary from rank " << r);
    if (r < size_t(transport.rank())) s.first_index += count;
    s.total += count;
    if (vote != '-') {
      voted = true;
      all = all && vote == '1';
    }
    s.scalar = {std::min(s.scalar.first, rlo), std::max(s.scalar.second, rhi)};
    if (float32) {
      const Float32Precision p = float32_precision(largest, mean_radius);
      if (p.coarser_than(s.float32)) s.float32 = p, s.float32_rank = static_cast<int>(r);
    }
    if (empty) continue;
    s.bounds.lo = s.bounds.empty ? rb.lo : glm::min(s.bounds.lo, rb.lo);
    s.bounds.hi = s.bounds.empty ? rb.hi : glm::max(s.bounds.hi, rb.hi);
    s.bounds.empty = false;
  }
  s.all_have_scalar = voted && all;
  return s;
}

void resolve_colors(RenderStyle& style, bool color_auto, const SceneSummary& scene) {
  if (color_auto) style.color_by = scene.all_have_scalar ? ColorBy::Scalar : ColorBy::Uniform;
  if (style.color_by != ColorBy::Scalar || style.scalar_range) return;
  style.scalar_range =
      scene.scalar.first <= scene.scalar.second ? scene.scalar : std::pair{0.0, 1.0};
}

void require_32bit_numbering(const SceneSummary& scene) {
  VKI_REQUIRE(scene.total <= UINT32_MAX, UsageError,
              scene.total << " particles over all ranks exceed 2^32 - 1");
}

}  // namespace vki::composite
