// `vkinsitu render`: one particle file (or generator) to one PNG, optionally with the depth and
// ID arrays, timed by stage. Every flag is checked and every output path is vetted before any
// work, and outputs are written atomically, so bad input never leaves a partial file behind.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/npy.hpp"
#include "io/particle_source.hpp"
#include "io/png_writer.hpp"
#include "render/compute_rasterizer.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"
#include "vk/device_select.hpp"

namespace vki::apps {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct RenderFlags {
  std::string particles, out, size = "1024x1024", camera, view, shading = "phong";
  std::string color_by = "auto", scalar_column, scalar_range, background = "26,26,26";
  std::string color = "230,150,60", depth_out, id_out, device = "auto";
  bool json = false;
};

void check_output_path(const std::string& path, const std::string& flag, const char* extension) {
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

FrameRequest make_request(const RenderFlags& f, const Particles& particles) {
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
  Bounds bounds = particle_bounds(particles);
  r.camera = f.camera.empty()
                 ? fit_view(parse_view(f.view.empty() ? "iso" : f.view), bounds, r.width, r.height)
                 : parse_camera(f.camera, bounds);
  r.want_depth = !f.depth_out.empty();
  r.want_ids = !f.id_out.empty();
  return r;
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

nlohmann::json to_json(const RenderFlags& f, const Frame& frame, const vk::DeviceInfo& device,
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
      {"image", {{"path", f.out}, {"width", frame.width}, {"height", frame.height}}},
      {"particles",
       {{"input", c.input},
        {"skipped", c.skipped},
        {"culled", c.culled},
        {"in_view", c.in_view()},
        {"large_footprint", c.large}}},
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

// Writes every requested output; they appear together, or (on any error) none of them does and
// files already at those paths stay as they were.
double write_outputs(const RenderFlags& f, const Frame& frame) {
  Clock::time_point start = Clock::now();
  StagedFiles files;
  write_png_rgba8(files, f.out, reinterpret_cast<const uint8_t*>(frame.rgba.data()), frame.width,
                  frame.height);
  if (!f.depth_out.empty())
    write_npy_f32(files, f.depth_out, frame.depth.data(), frame.height, frame.width);
  if (!f.id_out.empty())
    write_npy_i64(files, f.id_out, frame.ids.data(), frame.height, frame.width);
  files.commit();
  return ms_since(start);
}

// The outputs must be distinct files, however they are spelled.
void check_distinct_outputs(const RenderFlags& f) {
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

int run_render(const RenderFlags& f) {
  Clock::time_point start = Clock::now();
  check_output_path(f.out, "--out", ".png");
  if (!f.depth_out.empty()) check_output_path(f.depth_out, "--depth-out", ".npy");
  if (!f.id_out.empty()) check_output_path(f.id_out, "--id-out", ".npy");
  check_distinct_outputs(f);
  parse_extent(f.size, "--size");  // before the load, which may be slow

  Clock::time_point load_start = Clock::now();
  Particles particles;
  try {
    particles = load_particles(f.particles, f.scalar_column);
  } catch (const std::bad_alloc&) {
    throw UsageError("--particles " + f.particles + ": not enough host memory to load it");
  }
  double load_ms = ms_since(load_start);
  FrameRequest request = make_request(f, particles);

  vk::Context context(vk::ContextOptions{f.device});
  ComputeRasterizer rasterizer(context);
  Frame frame = rasterizer.render(particles, request);
  VKI_REQUIRE(context.validation_messages() == 0, Error,
              "the Vulkan validation layer reported " << context.validation_messages()
                                                      << " message(s); see above");
  double encode_ms = write_outputs(f, frame);
  double total_ms = ms_since(start);
  if (f.json)
    std::cout << to_json(f, frame, context.info(), load_ms, encode_ms, total_ms).dump(2) << "\n";
  else
    print_summary(f, frame, context.info(), load_ms, encode_ms, total_ms);
  return 0;
}

}  // namespace

Run add_render_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("render", "Render particles to a PNG image");
  auto f = std::make_shared<RenderFlags>();
  cmd->add_option("--particles", f->particles,
                  "FILE.npy | FILE.csv | LAMMPS dump | random:N[:SEED] | lattice:NX,NY,NZ | sample")
      ->required();
  cmd->add_option("--out", f->out, "Output PNG path")->required();
  cmd->add_option("--size", f->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--camera", f->camera, "eye=x,y,z:target=x,y,z:up=x,y,z:fov=DEG");
  cmd->add_option("--view", f->view, "Auto-fitted view: iso (default), front, top, side");
  cmd->add_option("--shading", f->shading, "flat | lambert | phong")->capture_default_str();
  cmd->add_option("--color-by", f->color_by, "auto | uniform | id | scalar")->capture_default_str();
  cmd->add_option("--color", f->color, "Uniform colour r,g,b (0..255)")->capture_default_str();
  cmd->add_option("--scalar-column", f->scalar_column, "Column holding the scalar (CSV, LAMMPS)");
  cmd->add_option("--scalar-range", f->scalar_range, "Colour map range lo,hi (default: data)");
  cmd->add_option("--background", f->background, "Background r,g,b (0..255)")
      ->capture_default_str();
  cmd->add_option("--depth-out", f->depth_out, "Also write ray distances, float32 (H,W) .npy");
  cmd->add_option("--id-out", f->id_out, "Also write visible particle indices, int64 (H,W) .npy");
  cmd->add_option("--device", f->device, "auto | gpu | cpu | INDEX (or VKINSITU_DEVICE)")
      ->capture_default_str();
  cmd->add_flag("--json", f->json, "Print timings and counts as one JSON object");
  return [f]() { return run_render(*f); };
}

}  // namespace vki::apps
