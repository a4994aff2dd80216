// A frame's GPU timestamps: present where the queue has timestamps, for the passes the frame
// ran and no others, and each part within the whole render time (summed over chunks).
#include <gtest/gtest.h>

#include "io/generators.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/test_context.hpp"

namespace vki::test {
namespace {

class FrameTimingsTest : public ValidatedTest {};

// `part` was timed iff `ran`, and lies within the render time.
void expect_part(const char* name, const std::optional<double>& part, bool ran,
                 const FrameTimings& t) {
  SCOPED_TRACE(name);
  ASSERT_EQ(part.has_value(), ran);
  if (!ran) return;
  EXPECT_GE(*part, 0.0);
  EXPECT_LE(*part, *t.render_ms);
}

TEST_F(FrameTimingsTest, EachPassThatRanIsTimed) {
  if (!context().info().compute_queue_has_timestamps) GTEST_SKIP() << "no timestamps";
  Particles p = random_particles(20011, 5);
  for (auto& s : p.spheres) s.radius *= 2.5;  // overlapping: occlusion culling has work
  const FrameRequest r = full_request(p, 173, 131, View::Iso);
  struct Variant {
    RasterOptions options;
    bool binned, culled, listed, survivors_binned;
  };
  const Variant variants[] = {
      {{.screen_bins = ScreenBins::Off, .occlusion_culling = OcclusionCulling::Off},
       false,
       false,
       false,
       false},
      {{.screen_bins = ScreenBins::On, .occlusion_culling = OcclusionCulling::Off},
       true,
       false,
       false,
       false},
      {{.screen_bins = ScreenBins::Off,
        .occlusion_culling = OcclusionCulling::On,
        .occlusion_survivors = OcclusionSurvivors::Workgroup},
       false,
       true,
       false,
       false},
      // Three chunks: the parts are sums over them.
      {{.screen_bins = ScreenBins::On,
        .occlusion_culling = OcclusionCulling::On,
        .occlusion_survivors = OcclusionSurvivors::List,
        .chunk_particles = 7000},
       true,
       true,
       true,
       false},
      {{.screen_bins = ScreenBins::Off,
        .occlusion_culling = OcclusionCulling::On,
        .occlusion_survivors = OcclusionSurvivors::Binned,
        .chunk_particles = 7000},
       false,
       true,
       true,
       true}};
  for (const Variant& v : variants) {
    SCOPED_TRACE(testing::Message()
                 << "binned " << v.binned << " culled " << v.culled << " listed " << v.listed);
    const Frame f = ComputeRasterizer(context(), v.options).render(p, r);
    ASSERT_EQ(f.occlusion_culled, v.culled);
    ASSERT_EQ(f.survivors_binned, v.survivors_binned);
    const FrameTimings& t = f.timings;
    ASSERT_TRUE(t.render_ms.has_value());
    expect_part("binning", t.binning_ms, v.binned, t);
    expect_part("shading", t.shading_ms, true, t);  // deferred: the default
    expect_part("occluders", t.occluders_ms, v.culled, t);
    expect_part("occlusion cull", t.occlusion_cull_ms, v.culled, t);
    expect_part("occlusion survivors", t.occlusion_survivors_ms, v.listed, t);
    // The survivor list's sort is a part of the survivors' time.
    expect_part("survivor binning", t.survivor_binning_ms, v.survivors_binned, t);
    if (v.survivors_binned) {
      EXPECT_LE(*t.survivor_binning_ms, *t.occlusion_survivors_ms);
    }
    const double parts = t.binning_ms.value_or(0) + *t.shading_ms + t.occluders_ms.value_or(0) +
                         t.occlusion_cull_ms.value_or(0) + t.occlusion_survivors_ms.value_or(0);
    EXPECT_LE(parts, *t.render_ms * (1 + 1e-9));
  }
}

}  // namespace
}  // namespace vki::test
