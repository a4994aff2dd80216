#include <cstdio>
#include <filesystem>

#include "apps/render_flags.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "io/particle_source.hpp"
#include "io/png_writer.hpp"
#include "render/camera.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki::apps {

Particles load_input(const std::string& spec, const std::string& scalar_column) {
  try {
    return load_particles(spec, scalar_column);
  } catch (const std::bad_alloc&) {
    throw UsageError("--particles " + spec + ": not enough host memory to load it");
  }
}

static void check_output_path(const std::string& path, const std::string& flag,
                              const char* extension) {
  namespace fs = std::filesystem;
  fs::path p(path);
  VKI_REQUIRE(p.extension() == extension, UsageError,
              flag << " " << path << ": the file name must end in " << extension);
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  VKI_REQUIRE(fs::is_directory(dir, ec), UsageError,
              flag << " " << path << ": directory " << dir.string() << " does not exist");
  VKI_REQUIRE(!fs::is_directory(p, ec), UsageError, flag << " " << path << ": is a directory");
}

// The outputs must be distinct files, however they are spelled.
void check_outputs(const RenderFlags& f) {
  check_output_path(f.out, "--out", ".png");
  if (!f.depth_out.empty()) check_output_path(f.depth_out, "--depth-out", ".npy");
  if (!f.id_out.empty()) check_output_path(f.id_out, "--id-out", ".npy");
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, fs::path>> outputs = {{"--out", f.out}};
  if (!f.depth_out.empty()) outputs.push_back({"--depth-out", f.depth_out});
  if (!f.id_out.empty()) outputs.push_back({"--id-out", f.id_out});
  for (auto& [flag, path] : outputs) path = fs::weakly_canonical(fs::absolute(path));
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = i + 1; j < outputs.size(); ++j)
      VKI_REQUIRE(outputs[i].second != outputs[j].second, UsageError,
                  outputs[i].first << " and " << outputs[j].first << " name the same file "
                                   << outputs[i].second.string()
                                   << "; they must name different files");
}

RasterOptions raster_options(const RenderFlags& f) {
  return {.renderer = parse_renderer(f.renderer),
          .screen_bins = parse_screen_bins(f.screen_bins),
          .shared_tiles = parse_shared_tiles(f.shared_tiles),
          .deferred_shading = parse_deferred_shading(f.deferred_shading),
          .occlusion_culling = parse_occlusion_culling(f.occlusion_culling)};
}

FrameRequest make_request(const RenderFlags& f, const Particles& particles, const Bounds& bounds) {
  FrameRequest r;
  Extent size = parse_extent(f.size, "--size");
  r.width = size.width;
  r.height = size.height;
  r.style.shading = parse_shading(f.shading);
  r.style.color_by = parse_color_by(f.color_by, particles);
  r.style.uniform_rgba = parse_rgb(f.color, "--color");
  r.style.background_rgba = parse_rgb(f.background, "--background");
  if (!f.scalar_range.empty()) r.style.scalar_range = parse_range(f.scalar_range, "--scalar-range");
  VKI_REQUIRE(f.camera.empty() || f.view.empty(), UsageError,
              "--camera and --view are alternatives; give one");
  r.camera = f.camera.empty()
                 ? fit_view(parse_view(f.view.empty() ? "iso" : f.view), bounds, r.width, r.height)
                 : parse_camera(f.camera, bounds);
  r.want_depth = !f.depth_out.empty();
  r.want_ids = !f.id_out.empty();
  r.quality = parse_quality(f.quality);
  r.splat_below_px = f.splat_below;
  return r;
}

// The outputs appear together, or (on any error) none of them does and files already at those
// paths stay as they were.
double write_outputs(const std::string& out, const std::string& depth_out,
                     const std::string& id_out, const Frame& frame, uint32_t row_begin,
                     uint32_t rows) {
  Clock::time_point start = Clock::now();
  if (rows == 0) rows = frame.height - row_begin;
  const uint64_t first = uint64_t{row_begin} * frame.width;
  StagedFiles files;
  write_png_rgba8(files, out, reinterpret_cast<const uint8_t*>(frame.rgba.data() + first),
                  frame.width, rows);
  if (!depth_out.empty())
    write_npy_f32(files, depth_out, frame.depth.data() + first, rows, frame.width);
  if (!id_out.empty()) write_npy_i64(files, id_out, frame.ids.data() + first, rows, frame.width);
  files.commit();
  return ms_since(start);
}

void warn_if_degraded(const std::optional<Float32Precision>& p, const std::string& spec) {
  if (p && p->degraded()) std::fprintf(stderr, "%s\n", float32_warning(*p, spec).c_str());
}

nlohmann::json float32_json(const std::optional<Float32Precision>& p) {
  if (!p) return nullptr;
  return {{"largest_coordinate", p->largest_coordinate},
          {"position_step", p->position_step},
          {"mean_radius", p->mean_radius},
          {"step_per_radius", p->step_per_radius()},
          {"degraded", p->degraded()}};
}

nlohmann::json frame_json(const std::string& out, const Frame& frame, const vk::DeviceInfo& device,
                          double load_ms, double encode_ms, double total_ms) {
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  const FrameCounts& c = frame.counts;
  return {
      {"device",
       {{"name", device.name},
        {"type", vk::device_type_name(device.type)},
        {"uuid", vk::uuid_string(device.uuid)}}},
      {"image", {{"path", out}, {"width", frame.width}, {"height", frame.height}}},
      {"particles",
       {{"input", c.input},
        {"skipped", c.skipped},
        {"culled", c.culled},
        {"in_view", c.in_view()},
        {"large_footprint", c.large},
        {"splats", c.splats},
        {"occluded", c.occluded}}},
      {"screen_binned", frame.screen_binned},
      {"occlusion_culled", frame.occlusion_culled},
      {"survivors_binned", frame.survivors_binned},
      {"pixels_batched", frame.pixels_batched},
      {"shared_tiles", frame.shared_tiles},
      {"deferred_shading", frame.deferred_shading},
      {"timings_ms",
       {{"load", load_ms},
        {"upload", frame.timings.upload_ms},
        {"render", optional(frame.timings.render_ms)},
        {"resolve", optional(frame.timings.resolve_ms)},
        {"readback", frame.timings.readback_ms},
        {"encode", encode_ms},
        {"total", total_ms}}},
  };
}

void print_summary(const RenderFlags& f, const Frame& frame, const vk::DeviceInfo& device,
                   double load_ms, double encode_ms, double total_ms) {
  auto gpu = [](const std::optional<double>& v) {
    return v ? std::to_string(*v).substr(0, std::to_string(*v).find('.') + 4) : "n/a";
  };
  std::printf("vkinsitu: wrote %s (%ux%u) on %s\n", f.out.c_str(), frame.width, frame.height,
              device.name.c_str());
  if (!f.depth_out.empty()) std::printf("vkinsitu: wrote %s (depth)\n", f.depth_out.c_str());
  if (!f.id_out.empty()) std::printf("vkinsitu: wrote %s (ids)\n", f.id_out.c_str());
  const FrameCounts& c = frame.counts;
  std::printf("particles: %llu input, %llu skipped (invalid), %llu culled, %llu in view\n",
              (unsigned long long)c.input, (unsigned long long)c.skipped,
              (unsigned long long)c.culled, (unsigned long long)c.in_view());
  std::printf(
      "stage ms:  load %.2f | upload %.2f | render %s | resolve %s | readback %.2f | "
      "encode %.2f | total %.2f\n",
      load_ms, frame.timings.upload_ms, gpu(frame.timings.render_ms).c_str(),
      gpu(frame.timings.resolve_ms).c_str(), frame.timings.readback_ms, encode_ms, total_ms);
}

}  // namespace vki::apps
