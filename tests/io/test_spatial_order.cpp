// sort_morton: a permutation that keeps each particle's global index and scalar, puts invalid
// spheres last, and makes neighbours in memory close in space.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/generators.hpp"
#include "io/spatial_order.hpp"

namespace vki {
namespace {

double mean_step(const Particles& p) {
  double sum = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    const Sphere &a = p.spheres[i - 1], &b = p.spheres[i];
    sum += std::hypot(a.x - b.x, a.y - b.y, a.z - b.z);
  }
  return sum / double(p.size() - 1);
}

TEST(SpatialOrder, IsAPermutationKeepingIndicesAndScalars) {
  Particles p = random_particles(5000, 3);
  p.spheres[10].radius = NAN;
  Particles sorted = p;
  sort_morton(sorted);
  ASSERT_EQ(sorted.size(), p.size());
  ASSERT_EQ(sorted.global_index.size(), p.size());
  std::vector<bool> seen(p.size(), false);
  for (size_t i = 0; i < sorted.size(); ++i) {
    uint32_t g = sorted.global_index[i];
    ASSERT_LT(g, p.size());
    EXPECT_FALSE(seen[g]);
    seen[g] = true;
    EXPECT_EQ(sorted.spheres[i].x, p.spheres[g].x);
    EXPECT_EQ(sorted.scalar[i], p.scalar[g]);
  }
  EXPECT_EQ(sorted.global_index.back(), 10u) << "invalid spheres go last";
}

TEST(SpatialOrder, ComposesWithExistingGlobalIndices) {
  Particles p = random_particles(100, 1);
  for (size_t i = 0; i < p.size(); ++i) p.global_index.push_back(uint32_t(1000 + 2 * i));
  Particles sorted = p;
  sort_morton(sorted);
  for (size_t i = 0; i < sorted.size(); ++i) {
    uint32_t g = sorted.global_index[i];
    size_t old = (g - 1000) / 2;
    EXPECT_EQ(sorted.spheres[i].y, p.spheres[old].y);
  }
}

TEST(SpatialOrder, NeighboursInMemoryAreCloseInSpace) {
  Particles p = random_particles(20000, 7);
  Particles sorted = p;
  sort_morton(sorted);
  EXPECT_LT(mean_step(sorted), 0.1 * mean_step(p));
}

TEST(SpatialOrder, EmptyAndDegenerateSets) {
  Particles empty;
  sort_morton(empty);
  EXPECT_EQ(empty.size(), 0u);
  Particles same;
  for (int i = 0; i < 3; ++i) same.spheres.push_back({1, 2, 3, 0.5});
  sort_morton(same);
  EXPECT_EQ(same.global_index, (std::vector<uint32_t>{0, 1, 2}));
}

}  // namespace
}  // namespace vki
