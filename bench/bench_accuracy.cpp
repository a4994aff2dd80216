// Accuracy benchmark: renders the same scenes with every renderer x quality and measures each
// against the exact double-precision reference (tests/reference/binned_ray_caster.hpp, which
// equals the brute-force ray caster): GPU time, PSNR of the shaded image, the percentage of
// pixels whose visible particle differs, and the largest relative depth error where it agrees.
// The reference is always exact quality, so fast quality's error is measured, not modelled away.
//   bench_accuracy [--quick] [--repeat 3] [--device auto] [--json-out rows.json]
// Prints a markdown table on stdout (progress on stderr); --json-out writes one object per row.
// A renderer that cannot be built or fails on this device is reported as an unavailable row.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/particle_source.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/reference/binned_ray_caster.hpp"
#include "tests/support/image_compare.hpp"
#include "util/command_line.hpp"
#include "util/error.hpp"
#include "util/exit_status.hpp"

namespace {

using vki::Frame;
using vki::FrameRequest;
using vki::Particles;

struct Scene {
  std::string spec;
  uint32_t width, height;
  double radius_scale = 1;  // < 1 shrinks every sphere: the same cloud, sub-pixel
  std::string name() const {
    char size[48];
    std::snprintf(size, sizeof size, " %ux%u", width, height);
    if (radius_scale == 1) return spec + size;
    char scale[32];
    std::snprintf(scale, sizeof scale, " radii x%g", radius_scale);
    return spec + scale + size;
  }
};

// Projected radii (iso view): random:1000000 at 1024x1024 about 1.2-3 px, at 512x512 half that,
// random:200000 at 512x512 about 1-2.5 px, so the thresholds split these clouds at different
// points; the sample bed's spheres are 5-9 px at 1024x1024 (no threshold touches them) and a
// quarter of that at 256x256; the shrunk 2M cloud is all sub-pixel (0.15-0.3 px).
std::vector<Scene> scenes(bool quick) {
  if (quick)
    return {{"random:100000", 512, 512}, {"sample", 256, 256}, {"random:400000", 256, 256, 0.25}};
  return {{"random:1000000", 1024, 1024}, {"random:1000000", 512, 512},
          {"random:200000", 512, 512},    {"sample", 1024, 1024},
          {"sample", 256, 256},           {"random:2000000", 512, 512, 0.25}};
}

struct Quality {
  vki::Quality quality;
  double splat_below_px;  // fast only
};

std::vector<Quality> qualities() {
  std::vector<Quality> q{{vki::Quality::Exact, 0}};
  for (double px : {0.25, 0.5, 1.0, 2.0}) q.push_back({vki::Quality::Fast, px});
  return q;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// PSNR of the RGB channels over every pixel, background included; nullopt when identical.
std::optional<double> psnr_db(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  double squared = 0;
  for (size_t p = 0; p < a.size(); ++p)
    for (int ch = 0; ch < 3; ++ch) {
      double d = double((a[p] >> (8 * ch)) & 255) - double((b[p] >> (8 * ch)) & 255);
      squared += d * d;
    }
  if (squared == 0) return std::nullopt;
  return 10 * std::log10(255.0 * 255.0 / (squared / (3.0 * a.size())));
}

// GPU time of the colour raster and its decode; nullopt where the device has no timestamps.
std::optional<double> gpu_ms(const Frame& f) {
  if (!f.timings.render_ms || !f.timings.resolve_ms) return std::nullopt;
  return *f.timings.render_ms + *f.timings.resolve_ms;
}

std::string fixed(const nlohmann::json& v, const char* format, const char* if_null) {
  if (v.is_null()) return if_null;
  char text[32];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

// "exact", or "fast 0.5 px".
std::string quality_label(const nlohmann::json& row) {
  if (row["quality"] == "exact") return "exact";
  return "fast " + fixed(row["splat_below"], "%g", "") + " px";
}

// One row: the first frame (RGBA, depth and IDs) is compared with the reference; it and
// repeat - 1 more frames without the ID pass (which the timing does not include) are timed.
nlohmann::json measure(vki::ComputeRasterizer& rasterizer, const Particles& particles,
                       FrameRequest request, const vki::test::ReferenceImage& reference,
                       const Quality& q, int repeat) {
  request.quality = q.quality;
  request.splat_below_px = q.splat_below_px;
  Frame first = rasterizer.render(particles, request);
  std::vector<double> times;
  if (auto t = gpu_ms(first)) times.push_back(*t);
  FrameRequest timed = request;
  timed.want_ids = false;
  for (int i = 1; i < repeat; ++i)
    if (auto t = gpu_ms(rasterizer.render(particles, timed))) times.push_back(*t);
  vki::test::Comparison c = vki::test::compare(first, reference);
  std::optional<double> psnr = psnr_db(first.rgba, reference.rgba);
  return {
      {"time_ms", times.empty() ? nlohmann::json() : nlohmann::json(median(times))},
      {"frames", times.size()},
      {"psnr_db", psnr ? nlohmann::json(*psnr) : nlohmann::json()},  // null: identical
      {"id_mismatch_pct", 100 * c.id_mismatch_fraction},
      {"max_rel_depth_err", c.max_relative_depth_error},
      {"max_rel_depth_err_grazing", c.max_relative_depth_error_grazing},
      {"splats", first.counts.splats},
      {"in_view", first.counts.in_view()},
  };
}

// Every quality of one renderer on one scene. A renderer that cannot be built or fails gives
// unavailable rows carrying the reason, and the benchmark goes on.
void measure_renderer(vki::vk::Context& context, vki::Renderer renderer, const Scene& scene,
                      const Particles& particles, const FrameRequest& request,
                      const vki::test::ReferenceImage& reference, int repeat,
                      std::vector<nlohmann::json>& rows) {
  std::unique_ptr<vki::ComputeRasterizer> rasterizer;
  std::string unavailable;
  try {
    rasterizer = std::make_unique<vki::ComputeRasterizer>(context, vki::RasterOptions{renderer});
  } catch (const std::exception& e) {
    unavailable = e.what();
  }
  for (const Quality& q : qualities()) {
    auto start = std::chrono::steady_clock::now();
    const bool fast = q.quality == vki::Quality::Fast;
    nlohmann::json row = {
        {"scene", scene.name()},
        {"renderer", renderer == vki::Renderer::Compute ? "compute" : "graphics"},
        {"quality", fast ? "fast" : "exact"},
        {"splat_below", fast ? nlohmann::json(q.splat_below_px) : nlohmann::json()},
        {"device", context.info().name},
    };
    if (rasterizer) {
      try {
        row.update(measure(*rasterizer, particles, request, reference, q, repeat));
      } catch (const std::exception& e) {
        row["unavailable"] = e.what();
      }
    } else {
      row["unavailable"] = unavailable;
    }
    std::fprintf(stderr, "  %s %s: %.1f s\n", row["renderer"].get<std::string>().c_str(),
                 quality_label(row).c_str(), seconds_since(start));
    rows.push_back(std::move(row));
  }
}

void print_table(const std::vector<nlohmann::json>& rows) {
  std::printf(
      "| scene | renderer | quality | splats | GPU ms | PSNR dB | ID mismatch %% | max rel depth "
      "err |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const nlohmann::json& r : rows) {
    std::printf("| %s | %s | %s | ", r["scene"].get<std::string>().c_str(),
                r["renderer"].get<std::string>().c_str(), quality_label(r).c_str());
    if (r.contains("unavailable")) {
      std::printf("unavailable: %s | | | | |\n", r["unavailable"].get<std::string>().c_str());
      continue;
    }
    std::printf("%llu | %s | %s | %s | %s |\n", r["splats"].get<unsigned long long>(),
                fixed(r["time_ms"], "%.3f", "n/a").c_str(),
                fixed(r["psnr_db"], "%.2f", "inf").c_str(),
                fixed(r["id_mismatch_pct"], "%.4f", "").c_str(),
                fixed(r["max_rel_depth_err"], "%.2e", "").c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Time against error of every renderer x quality, measured against the exact "
      "double-precision reference"};
  std::string device = "auto", json_out;
  int repeat = 3;
  bool quick = false;
  app.add_flag("--quick", quick, "Small scenes: a ~30 s run on lavapipe");
  app.add_option("--repeat", repeat, "Timed frames per row (median)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--device", device, "auto | gpu | cpu | INDEX")->capture_default_str();
  app.add_option("--json-out", json_out, "Write the rows as a JSON array to this file");
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  return vki::run_reporting_errors("bench_accuracy", [&] {
    std::ofstream json_file;
    if (!json_out.empty()) {
      json_file.open(json_out);
      VKI_REQUIRE(json_file, vki::UsageError, "--json-out " << json_out << ": cannot write");
    }
    vki::vk::Context context(vki::vk::ContextOptions{device});
    std::vector<nlohmann::json> rows;
    for (const Scene& scene : scenes(quick)) {
      auto start = std::chrono::steady_clock::now();
      Particles particles = vki::load_particles(scene.spec);
      for (vki::Sphere& s : particles.spheres) s.radius *= scene.radius_scale;
      FrameRequest request = vki::test::full_request(particles, scene.width, scene.height);
      request.style.color_by = vki::ColorBy::Scalar;
      vki::test::ReferenceImage reference = vki::test::binned_reference_render(particles, request);
      std::fprintf(stderr, "%s: reference in %.1f s\n", scene.name().c_str(), seconds_since(start));
      for (vki::Renderer renderer : {vki::Renderer::Compute, vki::Renderer::Graphics})
        measure_renderer(context, renderer, scene, particles, request, reference, repeat, rows);
    }
    print_table(rows);
    if (json_file.is_open()) json_file << nlohmann::json(rows).dump(2) << "\n";
    return 0;
  });
}
