#include "apps/demo_report.hpp"

#include <algorithm>
#include <cstdio>

#include "io/float32_precision.hpp"

namespace vki::apps {
namespace {

double share(double part, double whole) { return whole > 0 ? part / whole : 0; }

// The part of vki_visualize outside its four timed stages: command submission and waits,
// the readback of the image, agreement between ranks.
double other_ms(const VisTotals& v) {
  return std::max(0.0, v.visualize_ms - v.prepare_ms - v.render_ms - v.composite_ms - v.write_ms);
}

// Whether the run's coarsest float32 rounding moved sphere edges visibly (the rule of
// Float32Precision::degraded, which `vkinsitu render` warns by).
bool float32_degraded(const VisTotals& v) {
  return v.float32_step_per_radius > Float32Precision::kDegradedAbove;
}

// The coarsest float32 rounding of the run; null where the positions were float64.
nlohmann::json float32_report(const VisTotals& v) {
  if (v.float32_step_per_radius == 0) return nullptr;
  return {{"position_step", v.float32_position_step},
          {"step_per_radius", v.float32_step_per_radius},
          {"degraded", float32_degraded(v)}};
}

}  // namespace

double visible_vis_ms(const DemoReport& r) { return r.vis.snapshot_ms + r.vis.waited_ms; }

double steady_vis_ms(const DemoReport& r) {
  return std::max(0.0, visible_vis_ms(r) - r.vis.first_frame_ms);
}

double hidden_vis_ms(const DemoReport& r) {
  return std::max(0.0, r.vis.visualize_ms - r.vis.waited_ms);
}

void print_demo_table(const DemoReport& r) {
  const DemoPlan& p = *r.plan;
  const VisTotals& v = r.vis;
  const double frames = std::max<double>(1, static_cast<double>(v.frames));
  std::printf(
      "\nvkinsitu demo: %u particles, %llu steps, a frame every %llu, %ux%u, %d rank(s) x "
      "%u DEM thread(s), %s, %s\n",
      p.dem.particle_count, static_cast<unsigned long long>(p.steps),
      static_cast<unsigned long long>(p.every), p.vis.width, p.vis.height, r.ranks, p.threads,
      p.device_name.c_str(), p.async ? "asynchronous" : "synchronous");
  std::printf("  %-34s %12s %12s %9s\n", "stage", "total s", "per frame ms", "of total");
  auto row = [&](const char* name, double ms, bool per_frame) {
    char each[32] = "";
    if (per_frame) std::snprintf(each, sizeof each, "%.2f", ms / frames);
    std::printf("  %-34s %12.3f %12s %8.1f%%\n", name, ms / 1000, each, 100 * share(ms, r.wall_ms));
  };
  row("simulation (DEM steps)", r.simulation_ms, false);
  if (r.ranks > 1) row("  slab exchange (migrants, halos)", r.exchange_ms, false);
  row("visualization, main thread", visible_vis_ms(r), true);
  row("  first frame (setup included)", v.first_frame_ms, false);
  row("  snapshot (speeds, copies)", v.snapshot_ms, true);
  row(p.async ? "  waiting for the renderer" : "  vki_visualize", v.waited_ms, true);
  row("vki_visualize, whole", v.visualize_ms, true);
  row("  prepare (gather, agree)", v.prepare_ms, true);
  row("  render", v.render_ms, true);
  row("  composite", v.composite_ms, true);
  row("  write PNG", v.write_ms, true);
  row("  other (submits, readback, waits)", other_ms(v), true);
  row("total (wall)", r.wall_ms, false);
  std::printf(
      "  frames %llu, %.1f steps/s; visualization is %.1f%% of the total (%.1f%% on top "
      "of the simulation)\n",
      static_cast<unsigned long long>(v.frames), p.steps / std::max(1e-9, r.wall_ms / 1000),
      100 * share(visible_vis_ms(r), r.wall_ms), 100 * share(visible_vis_ms(r), r.simulation_ms));
  std::printf("  after the first frame: %.2f ms per frame, %.1f%% on top of the simulation\n",
              steady_vis_ms(r) / std::max<double>(1, static_cast<double>(v.frames) - 1),
              100 * share(steady_vis_ms(r), r.simulation_ms));
  if (p.async)
    std::printf(
        "  asynchronous: %.3f s of %.3f s of visualization hidden behind the simulation "
        "(%.1f%%)\n",
        hidden_vis_ms(r) / 1000, v.visualize_ms / 1000,
        100 * share(hidden_vis_ms(r), v.visualize_ms));
  if (v.float32_step_per_radius > 0)
    std::printf("  float32 positions: rounded to steps of %.3g, %.3g of the mean radius: %s\n",
                v.float32_position_step, v.float32_step_per_radius,
                float32_degraded(v) ? "degraded (above 1%, sphere edges move; give float64 "
                                      "positions or coordinates nearer the origin)"
                                    : "not degraded (within 1%)");
  std::printf("  frames: %s/frame_*.png; video: %s\n", p.out_dir.c_str(), r.video.c_str());
}

nlohmann::json demo_json(const DemoReport& r) {
  const DemoPlan& p = *r.plan;
  const VisTotals& v = r.vis;
  return {
      {"particles", p.dem.particle_count},
      {"steps", p.steps},
      {"every", p.every},
      {"image", {{"width", p.vis.width}, {"height", p.vis.height}}},
      {"ranks", r.ranks},
      {"threads", p.threads},
      {"device", p.device_name},
      {"async", p.async},
      {"frames", v.frames},
      {"out", p.out_dir},
      {"video", r.video},
      {"ms",
       {{"wall", r.wall_ms},
        {"simulation", r.simulation_ms},
        {"exchange", r.exchange_ms},
        {"visualization", visible_vis_ms(r)},
        {"snapshot", v.snapshot_ms},
        {"waited", v.waited_ms},
        {"visualize", v.visualize_ms},
        {"prepare", v.prepare_ms},
        {"render", v.render_ms},
        {"composite", v.composite_ms},
        {"write", v.write_ms},
        {"other", other_ms(v)},
        {"hidden", hidden_vis_ms(r)},
        {"first_frame", v.first_frame_ms},
        {"first_frame_stages",
         {{"prepare", v.first_stats.prepare_ms},
          {"render", v.first_stats.render_ms},
          {"composite", v.first_stats.composite_ms},
          {"write", v.first_stats.write_ms},
          {"visualize", v.first_stats.total_ms}}},
        {"steady_visualization", steady_vis_ms(r)}}},
      {"vis_share_of_total", share(visible_vis_ms(r), r.wall_ms)},
      {"vis_overhead_vs_simulation", share(visible_vis_ms(r), r.simulation_ms)},
      {"steady_overhead_vs_simulation", share(steady_vis_ms(r), r.simulation_ms)},
      {"hidden_share", share(hidden_vis_ms(r), v.visualize_ms)},
      {"bytes", {{"sent", v.bytes_sent}, {"received", v.bytes_received}}},
      {"float32", float32_report(v)},
  };
}

}  // namespace vki::apps
