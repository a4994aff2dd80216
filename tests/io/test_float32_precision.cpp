// float32_precision: the float32 spacing at the farthest drawable center, against the mean
// radius; float64 input is never flagged, and skipped spheres do not count.
#include <gtest/gtest.h>

#include <cmath>

#include "io/float32_precision.hpp"

namespace vki {
namespace {

Particles float32_scene(double offset, double radius) {
  Particles p;
  for (int i = 0; i < 4; ++i) p.spheres.push_back({offset + 0.25 * i, 0.5, -offset, radius});
  p.input_was_float32 = true;
  return p;
}

TEST(Float32Precision, Float64InputHasNoReport) {
  Particles p = float32_scene(1e6, 0.01);
  p.input_was_float32 = false;
  EXPECT_FALSE(float32_precision(p).has_value());
}

TEST(Float32Precision, StepIsTheFloat32SpacingAtTheFarthestCoordinate) {
  // 1e6 + 0.75 lies in [2^19, 2^20), where float32 values are 2^(19 - 23) = 1/16 apart.
  std::optional<Float32Precision> p = float32_precision(float32_scene(1e6, 0.01));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->largest_coordinate, 1e6 + 0.75);
  EXPECT_EQ(p->position_step, 0.0625);
  EXPECT_DOUBLE_EQ(p->mean_radius, 0.01);
  EXPECT_DOUBLE_EQ(p->step_per_radius(), 6.25);
  EXPECT_TRUE(p->degraded());
  // The same spheres near the origin: float32 is ample (2^-23 against 0.01).
  p = float32_precision(float32_scene(0.5, 0.01));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->position_step, std::ldexp(1.0, -23));
  EXPECT_FALSE(p->degraded());
  // The threshold is 1% of the mean radius: at 1e3 the step is 2^-14 = 6.1e-5.
  EXPECT_FALSE(float32_precision(float32_scene(1e3, 0.01))->degraded());
  EXPECT_TRUE(float32_precision(float32_scene(1e3, 0.005))->degraded());
}

TEST(Float32Precision, SkippedSpheresDoNotCount) {
  Particles p = float32_scene(0.5, 0.01);
  p.spheres.push_back({1e30, 0, 0, 0.01});  // finite, far, but its radius is NaN below
  p.spheres.back().radius = NAN;
  p.spheres.push_back({INFINITY, 0, 0, 0.01});
  p.spheres.push_back({2e6, 0, 0, -1});
  std::optional<Float32Precision> r = float32_precision(p);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->largest_coordinate, 1.25);
  EXPECT_DOUBLE_EQ(r->mean_radius, 0.01);
  Particles none;
  none.input_was_float32 = true;
  none.spheres.push_back({0, 0, 0, 0});
  EXPECT_FALSE(float32_precision(none).has_value());
}

TEST(Float32Precision, FromAReductionAndComparedAcrossRanks) {
  // What the GPU reduction hands over gives the same report as the host pass.
  const Float32Precision host = *float32_precision(float32_scene(1e6, 0.01));
  const Float32Precision reduced = float32_precision(1e6 + 0.75, 0.01);
  EXPECT_EQ(reduced.position_step, host.position_step);
  EXPECT_EQ(reduced.step_per_radius(), host.step_per_radius());
  EXPECT_EQ(float32_precision(0.0, 0.5).position_step, 0) << "all centres at the origin";
  // The coarser rank is the one whose step is larger against its own spheres, not the one
  // farther out: 1e3 with radius 1e-5 (step 6.1e-5, 6.1 radii) beats 1e6 with radius 1.
  const Float32Precision near_tiny = float32_precision(1e3, 1e-5);
  const Float32Precision far_big = float32_precision(1e6, 1.0);
  EXPECT_TRUE(near_tiny.coarser_than(far_big));
  EXPECT_FALSE(far_big.coarser_than(near_tiny));
  EXPECT_TRUE(far_big.coarser_than(std::nullopt)) << "any report beats none";
  EXPECT_FALSE(far_big.coarser_than(far_big)) << "ties keep the first";
}

TEST(Float32Precision, WarningNamesTheNumbersAndTheRemedy) {
  std::string w = float32_warning(*float32_precision(float32_scene(1e6, 0.01)), "far.npy");
  for (const char* word : {"far.npy", "float32", "0.0625", "6.25", "float64"})
    EXPECT_NE(w.find(word), std::string::npos) << word << " missing from: " << w;
}

}  // namespace
}  // namespace vki
