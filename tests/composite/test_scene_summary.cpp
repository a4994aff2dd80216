// agree_scene over virtual ranks: every rank gets the same bounds, counts, scalar vote and range,
// its own first global index, and the float32 rounding of the rank that is coarsest against its
// spheres (rank 1 here, not the last float32 rank, 2, nor the float64 rank 0).
#include <gtest/gtest.h>

#include <vector>

#include "composite/local_transport.hpp"
#include "composite/scene_summary.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

Particles rank_particles(int rank) {
  Particles p;
  if (rank == 0) {  // float64, with a scalar
    p.spheres = {{0, 0, 0, 0.5}, {1, 0, 0, 0.5}};
    p.scalar = {2.0, 3.0};
  } else if (rank == 1) {  // float32 10^6 out: a step of 1/16 against radii of 0.5
    p.spheres = {{1e6, 0, 0, 0.5}, {1e6 + 1, 0, 0, 0.5}, {NAN, 0, 0, 0.5}};
    p.input_was_float32 = true;
  } else if (rank == 2) {  // float32 near the origin: ample precision; no finite scalar
    p.spheres = {{0, 2, 0, 0.01}};
    p.scalar = {NAN};
    p.input_was_float32 = true;
  }  // rank 3 holds nothing and abstains
  return p;
}

std::vector<SceneSummary> agree(int ranks, Particles (*particles)(int)) {
  std::vector<SceneSummary> out(ranks);
  run_local_ranks(ranks,
                  [&](Transport& t) { out[t.rank()] = summarize_scene(t, particles(t.rank())); });
  return out;
}

TEST(SceneSummary, EveryRankAgreesOnTheWholeScene) {
  const std::vector<SceneSummary> s = agree(4, rank_particles);
  const uint64_t first[] = {0, 2, 5, 6};
  for (int r = 0; r < 4; ++r) {
    SCOPED_TRACE("rank " + std::to_string(r));
    EXPECT_EQ(s[r].total, 6u);
    EXPECT_EQ(s[r].first_index, first[r]);
    ASSERT_FALSE(s[r].bounds.empty);
    EXPECT_EQ(s[r].bounds.lo, glm::dvec3(-0.5, -0.5, -0.5));
    EXPECT_EQ(s[r].bounds.hi, glm::dvec3(1e6 + 1.5, 2.01, 0.5));
    EXPECT_FALSE(s[r].all_have_scalar) << "ranks 1 and 2 hold particles without one";
    EXPECT_EQ(s[r].scalar, std::make_pair(2.0, 3.0)) << "rank 2's NaN scalar widens nothing";
    ASSERT_TRUE(s[r].float32.has_value());
    EXPECT_EQ(s[r].float32->largest_coordinate, 1e6 + 1) << "the NaN sphere is not drawable";
    EXPECT_EQ(s[r].float32->position_step, 0.0625);
    EXPECT_EQ(s[r].float32->mean_radius, 0.5);
    EXPECT_TRUE(s[r].float32->degraded());
    EXPECT_EQ(s[r].float32_rank, 1);
  }
}

TEST(SceneSummary, TheColourRangeIsEveryRanksUnlessTheStyleNamesOne) {
  const SceneSummary scene = agree(4, rank_particles)[2];
  RenderStyle style;
  style.color_by = ColorBy::Scalar;
  resolve_colors(style, false, scene);
  EXPECT_EQ(style.scalar_range, std::make_pair(2.0, 3.0)) << "rank 0's scalars, on rank 2";
  style.scalar_range = std::pair{-1.0, 1.0};
  resolve_colors(style, false, scene);
  EXPECT_EQ(style.scalar_range, std::make_pair(-1.0, 1.0));
  RenderStyle uniform;
  resolve_colors(uniform, false, scene);
  EXPECT_FALSE(uniform.scalar_range.has_value()) << "no colour map, no range";
  SceneSummary none;
  none.scalar = {INFINITY, -INFINITY};
  style.scalar_range.reset();
  resolve_colors(style, false, none);
  EXPECT_EQ(style.scalar_range, std::make_pair(0.0, 1.0)) << "no rank has a finite scalar";
}

Particles float64_only(int rank) {
  Particles p = rank_particles(rank == 0 ? 0 : 3);
  p.input_was_float32 = rank == 1;  // float32, but with no sphere to judge
  return p;
}

TEST(SceneSummary, ColourAutoIsScalarOnlyWhenEveryRankWithParticlesHasOne) {
  RenderStyle mixed;  // ranks 1 and 2 hold particles without a scalar
  resolve_colors(mixed, true, agree(4, rank_particles)[0]);
  EXPECT_EQ(mixed.color_by, ColorBy::Uniform) << "rank 0 has a scalar, but not every rank";
  EXPECT_FALSE(mixed.scalar_range.has_value());
  RenderStyle all;  // only rank 0 holds particles, with a scalar
  resolve_colors(all, true, agree(3, float64_only)[2]);
  EXPECT_EQ(all.color_by, ColorBy::Scalar) << "on rank 2, which holds nothing";
  EXPECT_EQ(all.scalar_range, std::make_pair(2.0, 3.0));
  RenderStyle id;
  id.color_by = ColorBy::Id;
  resolve_colors(id, false, agree(3, float64_only)[1]);
  EXPECT_EQ(id.color_by, ColorBy::Id) << "a named colouring stays";
}

TEST(SceneSummary, GlobalNumbersMustFit32Bits) {
  SceneSummary scene;
  scene.total = UINT32_MAX;
  EXPECT_NO_THROW(require_32bit_numbering(scene));
  scene.total = uint64_t{UINT32_MAX} + 1;
  try {
    require_32bit_numbering(scene);
    FAIL() << "2^32 particles were accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "4294967296 particles over all ranks exceed 2^32 - 1");
  }
}

TEST(SceneSummary, NoFloat32ReportWithoutFloat32Spheres) {
  for (const SceneSummary& s : agree(3, float64_only)) {
    EXPECT_FALSE(s.float32.has_value());
    EXPECT_EQ(s.total, 2u);
    EXPECT_TRUE(s.all_have_scalar) << "the ranks without particles abstain";
  }
}

}  // namespace
}  // namespace vki::composite
