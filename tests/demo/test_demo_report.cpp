// The demo's closing report: the float32 rounding carries the same verdict `vkinsitu render`
// warns by (Float32Precision::degraded), in the table and in --json; float64 runs report none.
#include <gtest/gtest.h>

#include "apps/demo_report.hpp"
#include "io/float32_precision.hpp"

namespace vki::apps {
namespace {

DemoReport report_with(const DemoPlan& plan, double step_per_radius) {
  DemoReport r;
  r.plan = &plan;
  r.vis.frames = 3;
  r.vis.float32_position_step = step_per_radius == 0 ? 0 : 1.0 / 1024;
  r.vis.float32_step_per_radius = step_per_radius;
  return r;
}

std::string table_of(const DemoReport& r) {
  testing::internal::CaptureStdout();
  print_demo_table(r);
  return testing::internal::GetCapturedStdout();
}

TEST(DemoReport, Float32RoundingIsJudgedByTheRenderCommandsRule) {
  const DemoPlan plan;
  const double rule = Float32Precision::kDegradedAbove;
  const nlohmann::json fine = demo_json(report_with(plan, rule / 2))["float32"];
  EXPECT_EQ(fine["degraded"], false);
  EXPECT_EQ(fine["step_per_radius"], rule / 2);
  EXPECT_EQ(demo_json(report_with(plan, rule * 2))["float32"]["degraded"], true);
  EXPECT_NE(table_of(report_with(plan, rule / 2)).find("not degraded (within 1%)"),
            std::string::npos);
  const std::string degraded = table_of(report_with(plan, rule * 2));
  EXPECT_NE(degraded.find(": degraded (above 1%"), std::string::npos) << degraded;
}

TEST(DemoReport, Float64RunsReportNoRounding) {
  const DemoPlan plan;
  EXPECT_TRUE(demo_json(report_with(plan, 0))["float32"].is_null());
  EXPECT_EQ(table_of(report_with(plan, 0)).find("float32"), std::string::npos);
}

}  // namespace
}  // namespace vki::apps
