// Render benchmark: times the compute (or graphics) renderer on one scene, repeated, and prints the
// median of each stage with the device named. Speed goals live here, never in tests.
//   bench_render [--particles random:1000000] [--size 1024x1024] [--repeat 20] [--device auto]
//                [--renderer compute|graphics] [--order input|morton] [--quality exact|fast]
//                [--screen-bins auto|on|off] [--shared-tiles auto|on|off] [--screen-bins-x N]
//                [--deferred-shading auto|on|off] [--early-depth-test on|off]
//                [--occlusion-culling auto|on|off] [--occlusion-survivors
//                auto|workgroup|list|binned] [--marked-runs-every N] [--cull-streams N]
//                [--cull-batches N] [--coarse-words on|off] [--occluder-history auto|on|off]
//                [--move F]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "io/particle_source.hpp"
#include "io/spatial_order.hpp"
#include "render/compute_rasterizer.hpp"
#include "shaders/spirv.hpp"
#include "util/clock.hpp"
#include "util/command_line.hpp"
#include "util/error.hpp"
#include "util/exit_status.hpp"
#include "util/parallel.hpp"
#include "util/parse.hpp"

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The driver's statistics (registers, instructions) of every compute pipeline the context made,
// where it captures them; null where the device reports none.
nlohmann::json pipelines_json(const vki::vk::Context& context) {
  if (!context.pipeline_statistics_enabled()) return nullptr;
  nlohmann::json pipelines = nlohmann::json::array();
  for (const vki::vk::ComputePipeline* pipeline : context.pipelines()) {
    nlohmann::json statistics = nlohmann::json::object();
    for (const vki::vk::PipelineStatistic& s : pipeline->statistics()) statistics[s.name] = s.value;
    pipelines.push_back({{"shader", vki::shaders::name_of(pipeline->spirv())},
                         {"specialization", pipeline->specialization()},
                         {"statistics", statistics}});
  }
  return pipelines;
}

// A simulation's step, for frames that follow each other (--move): each coordinate of each
// particle moved by up to `fraction` of its radius, the same on every machine (a hash of the
// particle, the step and the axis; no generator's sequence). On every core: on one, 10^8
// particles take seconds, in which a GPU lowers its clocks and the next frame runs slow (an
// H100's resolve, which no particle touches, took 1.5x as long after it).
void move_particles(vki::Particles& particles, double fraction, uint64_t step) {
  vki::parallel_for(particles.size(), [&](uint64_t begin, uint64_t end) {
    for (uint64_t i = begin; i < end; ++i) {
      vki::Sphere& s = particles.spheres[i];
      double* axes[3] = {&s.x, &s.y, &s.z};
      for (uint64_t axis = 0; axis < 3; ++axis) {
        uint64_t h = (i * 3 + axis) ^ (step * 0x9e3779b97f4a7c15ull);
        h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;  // splitmix64's finalizer
        h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
        h ^= h >> 31;
        const double unit = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
        *axes[axis] += (2.0 * unit - 1.0) * fraction * s.radius;
      }
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times the compute rasterizer on one scene and prints median stage times"};
  std::string spec = "random:1000000", size = "1024x1024", device = "auto";
  int repeat = 20;
  uint32_t large_threshold = vki::RasterOptions{}.large_threshold;
  uint32_t bins_x = vki::RasterOptions{}.screen_bins_x;
  uint32_t marked_runs_every = 0, cull_streams = 0, cull_batches = 0, cull_parts = 0;
  std::string renderer = "compute", screen_bins = "auto", shared_tiles = "auto";
  std::string deferred_shading = "auto", early_depth_test = "on", occlusion = "auto";
  std::string occluder_history = "auto", coarse_words = "on";
  std::string survivors = "auto", pixel_batch = "auto";
  std::string order = "input", quality = "exact", shading = "phong", view = "iso";
  double splat_below = vki::FrameRequest{}.splat_below_px;
  double move = 0;
  app.add_option("--particles", spec, "Particle spec or file")->capture_default_str();
  app.add_option("--size", size, "Image size WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--repeat", repeat, "Timed frames (after one warm-up)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--device", device, "auto | gpu | cpu | INDEX")->capture_default_str();
  app.add_option("--large-threshold", large_threshold, "Footprint pixels before the large pass")
      ->capture_default_str();
  app.add_option("--renderer", renderer, "compute | graphics")
      ->check(CLI::IsMember({"compute", "graphics"}))
      ->capture_default_str();
  app.add_option("--order", order, "input | morton (sort the particles first, see spatial_order)")
      ->check(CLI::IsMember({"input", "morton"}))
      ->capture_default_str();
  app.add_option("--screen-bins", screen_bins, "auto | on | off (screen-binned order)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--shared-tiles", shared_tiles,
                 "auto | on | off (binned frames draw in shared key tiles where they fit)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--deferred-shading", deferred_shading,
                 "auto | on | off (shade once per pixel after pass 1; auto: on)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--early-depth-test", early_depth_test,
                 "on | off (read a pixel's key before its atomicMin)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--occluder-history", occluder_history,
                 "auto | on | off (culled frames mark the frame before's front first; auto: where "
                 "the survivors are listed; every timed frame follows one of the same scene, the "
                 "best case, unless --move)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--occlusion-culling", occlusion,
                 "auto | on | off (draw a sample, then skip spheres behind its keys)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--occlusion-survivors", survivors,
                 "auto | workgroup | list | binned (how occlusion culling draws the spheres it "
                 "keeps; auto: workgroup on a CPU device; on GPUs list, binned for keys over "
                 "32 MiB)")
      ->check(CLI::IsMember({"auto", "workgroup", "list", "binned"}))
      ->capture_default_str();
  app.add_option("--pixel-batch", pixel_batch,
                 "auto | on | off (read 4 pixels' keys ahead of their updates; auto: on GPUs in "
                 "culled frames with keys over 32 MiB)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--marked-runs-every", marked_runs_every,
                 "Occlusion culling with a survivor list: the first pass marks one run of 8 "
                 "particles in every N (0: 2, or 4 after the occluder history's marks)")
      ->capture_default_str();
  app.add_option("--cull-streams", cull_streams,
                 "Occlusion culling with a survivor list: pass 1 reads from N places of the input "
                 "at once (0: the default)")
      ->capture_default_str();
  app.add_option("--cull-batches", cull_batches,
                 "Occlusion culling with a survivor list: each thread of pass 1 tests N particles "
                 "(0: the default)")
      ->capture_default_str();
  app.add_option("--cull-parts", cull_parts,
                 "Occlusion culling with a survivor list: pass 1 in N parts, the dilated marks "
                 "rebuilt between them (0: the default)")
      ->capture_default_str();
  app.add_option("--coarse-words", coarse_words,
                 "Occlusion culling with a survivor list: pass 1 reads the coarse word of a "
                 "sphere's centre before its own")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--screen-bins-x", bins_x,
                 "Screen bins across (and down) the image without shared tiles, 1..64")
      ->capture_default_str();
  app.add_option("--quality", quality, "exact | fast")->capture_default_str();
  app.add_option("--splat-below", splat_below, "fast: splat radius threshold, pixels")
      ->capture_default_str();
  app.add_option("--shading", shading, "flat | lambert | phong")->capture_default_str();
  bool pipeline_stats = false;
  app.add_flag("--pipeline-stats", pipeline_stats,
               "Adds \"pipelines\": the driver's statistics (registers, instructions) of each "
               "compute pipeline the frames used, null where the device reports none");
  app.add_option("--view", view, "iso | front | top | side")->capture_default_str();
  app.add_option("--move", move,
                 "Before each frame every particle moves by up to F of its radius along each axis "
                 "(a simulation's step; 0: the same scene every frame)")
      ->capture_default_str();
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  return vki::run_reporting_errors("bench_render", [&] {
    VKI_REQUIRE(std::isfinite(move) && move >= 0, vki::UsageError,
                "--move: expected a finite fraction of a radius >= 0, got " << move);
    vki::Particles particles = vki::load_particles(spec);
    if (order == "morton") vki::sort_morton(particles);
    vki::Extent extent = vki::parse_extent(size, "--size");
    vki::FrameRequest request;
    request.width = extent.width;
    request.height = extent.height;
    request.camera = vki::fit_view(vki::parse_view(view), vki::particle_bounds(particles),
                                   extent.width, extent.height);
    request.quality = vki::parse_quality(quality);
    request.splat_below_px = splat_below;
    request.style.shading = vki::parse_shading(shading);
    request.style.color_by = vki::ColorBy::Scalar;
    vki::vk::Context context(
        vki::vk::ContextOptions{.device = device, .pipeline_statistics = pipeline_stats});
    vki::RasterOptions options;
    options.large_threshold = large_threshold;
    options.renderer = vki::parse_renderer(renderer);
    options.screen_bins = vki::parse_screen_bins(screen_bins);
    options.screen_bins_x = bins_x;
    options.marked_runs_every = marked_runs_every;
    options.cull_streams = cull_streams;
    options.cull_batches = cull_batches;
    options.cull_parts = cull_parts;
    options.coarse_words = coarse_words == "on";
    options.shared_tiles = vki::parse_shared_tiles(shared_tiles);
    options.deferred_shading = vki::parse_deferred_shading(deferred_shading);
    options.early_depth_test = early_depth_test == "on";
    options.occluder_history = vki::parse_occluder_history(occluder_history);
    options.occlusion_culling = vki::parse_occlusion_culling(occlusion);
    options.occlusion_survivors = vki::parse_occlusion_survivors(survivors);
    options.pixel_batch = vki::parse_pixel_batch(pixel_batch);
    vki::ComputeRasterizer rasterizer(context, options);
    rasterizer.render(particles, request);  // warm-up: pipelines, allocations
    std::vector<double> moving, upload, render, binning, shading, resolve, readback, total;
    std::vector<double> occluders, occlusion_cull, occlusion_survivors, survivor_binning;
    vki::FrameCounts counts;
    bool binned = false, tiles = false, deferred = false, occluding = false,
         survivors_binned = false, pixels_batched = false, history = false;
    for (int i = 0; i < repeat; ++i) {
      const vki::Clock::time_point move_start = vki::Clock::now();
      if (move > 0) move_particles(particles, move, static_cast<uint64_t>(i));
      moving.push_back(vki::ms_since(move_start));
      vki::Frame f = rasterizer.render(particles, request);
      upload.push_back(f.timings.upload_ms);
      render.push_back(f.timings.render_ms.value_or(0));
      binning.push_back(f.timings.binning_ms.value_or(0));
      shading.push_back(f.timings.shading_ms.value_or(0));
      occluders.push_back(f.timings.occluders_ms.value_or(0));
      occlusion_cull.push_back(f.timings.occlusion_cull_ms.value_or(0));
      occlusion_survivors.push_back(f.timings.occlusion_survivors_ms.value_or(0));
      survivor_binning.push_back(f.timings.survivor_binning_ms.value_or(0));
      resolve.push_back(f.timings.resolve_ms.value_or(0));
      readback.push_back(f.timings.readback_ms);
      total.push_back(f.timings.total_ms);
      counts = f.counts;
      binned = f.screen_binned;
      tiles = f.shared_tiles;
      deferred = f.deferred_shading;
      occluding = f.occlusion_culled;
      survivors_binned = f.survivors_binned;
      pixels_batched = f.pixels_batched;
      history = f.occluder_history;
    }
    nlohmann::json out = {
        {"device", context.info().name},
        {"particles", spec},
        {"size", size},
        {"repeat", repeat},
        {"renderer", renderer},
        {"order", order},
        {"quality", quality},
        {"shading", shading},
        {"view", view},
        {"large_threshold", large_threshold},
        {"screen_binned", binned},
        {"shared_tiles", tiles},
        {"deferred_shading", deferred},
        {"screen_bins_x", bins_x},
        {"marked_runs_every", marked_runs_every},
        {"cull_streams", cull_streams},
        {"cull_batches", cull_batches},
        {"cull_parts", cull_parts},
        {"coarse_words", options.coarse_words},
        {"move", move},
        {"early_depth_test", options.early_depth_test},
        {"occlusion_culled", occluding},
        {"occlusion_survivors", survivors},
        {"survivors_binned", survivors_binned},
        {"occluder_history", history},
        {"pixels_batched", pixels_batched},
        {"in_view", counts.in_view()},
        {"occluded", counts.occluded},
        {"large_footprint", counts.large},
        {"splats", counts.splats},
        {"median_ms",
         {{"move", median(moving)},  // on the host, before the frame (--move)
          {"upload", median(upload)},
          {"render", median(render)},
          {"binning", median(binning)},
          {"shading", median(shading)},
          {"occluders", median(occluders)},
          {"occlusion_cull", median(occlusion_cull)},
          {"occlusion_survivors", median(occlusion_survivors)},
          {"survivor_binning", median(survivor_binning)},
          {"resolve", median(resolve)},
          {"readback", median(readback)},
          {"total", median(total)}}},
    };
    if (pipeline_stats) out["pipelines"] = pipelines_json(context);
    std::printf("%s\n", out.dump().c_str());
    return 0;
  });
}
