#include "apps/demo_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <limits>
#include <sstream>
#include <thread>

#include "insitu/config.hpp"
#include "render/camera.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"

namespace vki::apps {
namespace {

// The defaults: on lavapipe (2 cores) the whole run takes about a minute at 1024x1024 (measured,
// docs/demo.md); on a discrete GPU the DEM, which still runs on the CPU, sets the pace.
struct Defaults {
  uint64_t particles, steps, every;
  const char* size;
};
constexpr Defaults kCpuDefaults = {20000, 8000, 100, "1024x1024"};
constexpr Defaults kGpuDefaults = {200000, 3000, 30, "2048x2048"};
// --backend cuda: the CUDA DEM does about 1000 steps/s at 1M particles on an H200, so a bed
// ten times the CPU GPU default still runs at interactive pace.
constexpr Defaults kCudaDefaults = {2000000, 5000, 50, "2048x2048"};

constexpr uint64_t kReferenceParticles = 20000;  // the size dem::DemConfig's box is made for
constexpr uint64_t kMaxParticles = 100000000;
constexpr double kSpeedRange[2] = {0.0, 0.5};  // m/s: the jets' plumes saturate the colour map

template <size_t N>
int choose(const std::string& value, const std::array<const char*, N>& names, const char* flag) {
  std::string all;
  for (size_t i = 0; i < N; ++i) {
    if (value == names[i]) return static_cast<int>(i);
    if (i > 0) all += '|';
    all += names[i];
  }
  throw UsageError(std::string(flag) + " " + value + ": must be one of " + all);
}

uint64_t positive(const std::string& text, uint64_t fallback, const char* flag) {
  if (text.empty()) return fallback;
  const uint64_t value = parse_u64(text, flag);
  VKI_REQUIRE(value >= 1, UsageError, flag << " " << text << ": must be at least 1");
  return value;
}

// The vessel the camera frames: the box up to the top of the gassed bed region, so the camera
// stays put while particles move (the API's auto views would refit to the particles every frame).
Bounds vessel(const dem::DemConfig& bed) {
  Bounds b;
  b.hi = {bed.box[0], bed.box[1], std::min(bed.box[2], bed.gas.bed_height)};
  b.empty = false;
  return b;
}

// The default view: from the front, a little from the right and above, so both the bubbling
// face and the heaving top show; the eye is as close as lets every corner of the vessel fit.
Camera bed_view(const Bounds& vessel, uint32_t width, uint32_t height) {
  Camera camera;
  camera.target = 0.5 * (vessel.lo + vessel.hi);
  camera.eye = camera.target + glm::dvec3(0.35, -1.0, 0.4);
  const CameraBasis basis = camera_basis(camera, width, height);
  double distance = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = {corner & 1 ? vessel.hi.x : vessel.lo.x,
                          corner & 2 ? vessel.hi.y : vessel.lo.y,
                          corner & 4 ? vessel.hi.z : vessel.lo.z};
    const glm::dvec3 p = c - camera.target;
    const double depth = glm::dot(p, basis.forward);
    distance = std::max({distance, std::abs(glm::dot(p, basis.right)) / basis.tan_x - depth,
                         std::abs(glm::dot(p, basis.up)) / basis.tan_y - depth});
  }
  camera.eye = camera.target - 1.08 * distance * basis.forward;  // an 8% margin
  return camera;
}

void set_camera(const DemoFlags& f, const dem::DemConfig& bed, vki_config& vis) {
  VKI_REQUIRE(f.camera.empty() || f.view.empty(), UsageError,
              "--camera and --view are alternatives; give one");
  Camera camera;
  const std::string view = f.view.empty() ? "bed" : f.view;
  if (!f.camera.empty())
    camera = parse_camera(f.camera, vessel(bed));
  else if (view == "bed")
    camera = bed_view(vessel(bed), vis.width, vis.height);
  else {
    choose(view, std::array<const char*, 5>{"bed", "iso", "front", "top", "side"}, "--view");
    camera = fit_view(parse_view(view), vessel(bed), vis.width, vis.height);
  }
  camera_basis(camera, vis.width, vis.height);  // a degenerate camera is a --camera error
  vis.view = VKI_VIEW_CAMERA;
  const glm::dvec3* from[3] = {&camera.eye, &camera.target, &camera.up};
  double* to[3] = {vis.camera_eye, vis.camera_target, vis.camera_up};
  for (int i = 0; i < 3; ++i) to[i][0] = from[i]->x, to[i][1] = from[i]->y, to[i][2] = from[i]->z;
  vis.fov_deg = camera.fov_y_deg;
}

void set_style(const DemoFlags& f, vki_config& vis) {
  vis.shading = static_cast<vki_shading>(choose(f.shading, insitu::kShadingNames, "--shading"));
  vis.color_by = VKI_COLOR_SCALAR;  // the speed
  vis.fixed_scalar_range = 1;
  vis.scalar_range[0] = kSpeedRange[0];
  vis.scalar_range[1] = kSpeedRange[1];
  if (!f.scalar_range.empty()) {
    const auto parts = split(f.scalar_range, ',');
    VKI_REQUIRE(parts.size() == 2, UsageError,
                "--scalar-range " << f.scalar_range << ": expected lo,hi");
    vis.scalar_range[0] = parse_double(parts[0], "--scalar-range");
    vis.scalar_range[1] = parse_double(parts[1], "--scalar-range");
    VKI_REQUIRE(vis.scalar_range[0] < vis.scalar_range[1], UsageError,
                "--scalar-range " << f.scalar_range << ": lo must be below hi");
  }
  vis.strategy =
      static_cast<vki_strategy>(choose(f.strategy, insitu::kStrategyNames, "--strategy"));
  vis.codec = static_cast<vki_codec>(choose(f.codec, insitu::kCodecNames, "--codec"));
  vis.pipeline =
      static_cast<vki_pipeline>(choose(f.pipeline, insitu::kPipelineNames, "--pipeline"));
}

void set_output(const DemoFlags& f, vki_config& vis) {
  namespace fs = std::filesystem;
  std::error_code ec;
  VKI_REQUIRE(!f.out.empty(), UsageError, "--out: empty directory name");
  VKI_REQUIRE(!fs::exists(f.out, ec) || fs::is_directory(f.out, ec), UsageError,
              "--out " << f.out << ": exists and is not a directory");
  const std::string pattern = (fs::path(f.out) / "frame_{step:06}.png").string();
  VKI_REQUIRE(pattern.size() < sizeof vis.output, UsageError,
              "--out " << f.out << ": path longer than " << sizeof vis.output - 20 << " bytes");
  std::strcpy(vis.output, pattern.c_str());
  vis.write_in_background =
      choose(f.write, std::array<const char*, 2>{"sync", "background"}, "--write");
}

}  // namespace

dem::DemConfig fluidized_bed(uint64_t particles) {
  dem::DemConfig bed;
  bed.particle_count = static_cast<uint32_t>(particles);
  const double scale = std::cbrt(static_cast<double>(particles) / kReferenceParticles);
  for (double& side : bed.box) side *= scale;
  bed.gas.bed_height *= scale;
  bed.gas.jet_count = static_cast<uint32_t>(std::max(1.0, std::round(bed.gas.jet_count * scale)));
  return bed;
}

bool wants_cuda(const DemoFlags& f, bool cuda_machine) {
  // The default is a run that works: the CUDA DEM has no snapshot to render from.
  if (f.backend.empty()) return cuda_machine && !f.async;
  VKI_REQUIRE(f.backend == "cpu" || f.backend == "cuda", UsageError,
              "--backend " << f.backend << ": must be one of cpu|cuda");
  return f.backend == "cuda";
}

DemoPlan make_demo_plan(const DemoFlags& f, const DemoMachine& machine) {
  DemoPlan plan;
  plan.cuda = wants_cuda(f, machine.cuda);
  if (plan.cuda) {
#ifndef VKINSITU_HAVE_CUDA
    throw UsageError(
        "--backend cuda: not available (this build has no CUDA: VKINSITU_CUDA=OFF); use cpu");
#endif
    VKI_REQUIRE(machine.cuda, UsageError,
                "--backend cuda: not available (no CUDA device found); use cpu");
    VKI_REQUIRE(!f.async, UsageError,
                "--async with --backend cuda: not supported (the DEM writes the zero-copy "
                "buffers the frame renders from); drop --async, the GPU overlaps nothing here");
  }
  const bool gpu = machine.gpu;
  const Defaults& d = plan.cuda ? kCudaDefaults : gpu ? kGpuDefaults : kCpuDefaults;
  plan.gpu_defaults = gpu;
  plan.device_name = machine.device_name;
  const unsigned ranks_per_node = machine.ranks_per_node;
  const uint64_t particles = positive(f.particles, d.particles, "--particles");
  VKI_REQUIRE(particles <= kMaxParticles, UsageError,
              "--particles " << particles << ": at most " << kMaxParticles);
  plan.steps = positive(f.steps, d.steps, "--steps");
  plan.every = positive(f.every, d.every, "--every");
  VKI_REQUIRE(plan.every <= UINT32_MAX, UsageError, "--every " << plan.every << ": too large");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const uint64_t threads =
      positive(f.threads, std::max(1u, cores / std::max(1u, ranks_per_node)), "--threads");
  VKI_REQUIRE(threads <= 1024, UsageError, "--threads " << threads << ": at most 1024");
  plan.threads = static_cast<unsigned>(threads);
  plan.dem = fluidized_bed(particles);
  dem::validate(plan.dem);

  plan.vis = vki_config_default();
  const Extent size = parse_extent(f.size.empty() ? d.size : f.size, "--size");
  plan.vis.width = size.width;
  plan.vis.height = size.height;
  set_camera(f, plan.dem, plan.vis);
  set_style(f, plan.vis);
  VKI_REQUIRE(plan.vis.pipeline != VKI_PIPELINE_GGG || machine.cuda, UsageError,
              "--pipeline ggg combines with CUDA, and this run has none (it needs a CUDA build "
              "and device); use gcg or gcc");
  set_output(f, plan.vis);
  plan.vis.every = static_cast<uint32_t>(plan.every);
  VKI_REQUIRE(f.device.size() < sizeof plan.vis.device, UsageError,
              "--device " << f.device << ": too long");
  std::strcpy(plan.vis.device, f.device.c_str());
  plan.out_dir = f.out;
  plan.async = f.async;
  plan.json = f.json;
  plan.video = !f.no_video;
  if (const char* fail = std::getenv("VKINSITU_DEMO_FAIL")) {
    const std::vector<std::string_view> parts = split(fail, ':');
    VKI_REQUIRE(parts.size() == 2, UsageError,
                "VKINSITU_DEMO_FAIL: '" << fail << "' is not RANK:STEP");
    plan.fail_rank = static_cast<int>(std::min<uint64_t>(
        parse_u64(parts[0], "VKINSITU_DEMO_FAIL's rank"), std::numeric_limits<int>::max()));
    plan.fail_step = parse_u64(parts[1], "VKINSITU_DEMO_FAIL's step");
  }
  return plan;
}

void injected_failure(const DemoPlan& plan, int rank, uint64_t first, uint64_t last) {
  VKI_REQUIRE(rank != plan.fail_rank || plan.fail_step < first || plan.fail_step > last, Error,
              "the DEM failed at step " << plan.fail_step << " (VKINSITU_DEMO_FAIL)");
}

std::string describe_run(const DemoPlan& plan) {
  const dem::DemConfig& d = plan.dem;
  std::ostringstream out;
  out.precision(17);
  out << d.particle_count << " particles in a " << d.box[0] << " x " << d.box[1] << " x "
      << d.box[2] << " m box (seed " << d.seed << "), " << plan.steps << " steps, a "
      << plan.vis.width << "x" << plan.vis.height << " frame every " << plan.every << " into "
      << plan.out_dir << (plan.async ? ", --async" : "")
      << (plan.cuda ? ", CUDA DEM" : ", CPU DEM");
  return out.str();
}

}  // namespace vki::apps
