// `vkinsitu demo`: the fluidized bed (dem/) stepped on the CPU (or the GPU: demo_cuda.hpp) and
// visualized in situ through the public C++ API (vkinsitu.hpp), every K steps, into
// <out>/frame_<step>.png (and demo.mp4 when ffmpeg is present), with a progress bar and a closing
// table of where the time went. Under an MPI launcher every rank steps its slab of the bed and the
// frames are composited sort-last. Flags are checked before anything runs or is written; every
// failure after that is collective (the API agrees on errors) or, in a DEM step, stops every rank
// (step_or_stop_all), so no rank hangs.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

#include "apps/commands.hpp"
#include "apps/demo_options.hpp"
#include "apps/demo_progress.hpp"
#include "apps/demo_ranks.hpp"
#include "apps/demo_report.hpp"
#include "apps/demo_video.hpp"
#include "apps/demo_visualizer.hpp"
#ifdef VKINSITU_HAVE_CUDA
#include "apps/demo_cuda.hpp"
#include "cuda_interop/vulkan_device.hpp"
#endif
#include "util/clock.hpp"
#include "util/error.hpp"
#include "vk/context.hpp"
#include "vk/device_select.hpp"
#ifdef VKINSITU_HAVE_MPI
#include "composite/mpi_transport.hpp"
#endif

namespace vki::apps {
namespace {

std::unique_ptr<DemoRanks> open_ranks([[maybe_unused]] bool async) {  // unused without MPI
#ifdef VKINSITU_HAVE_MPI
  if (composite::launched_by_mpi()) return mpi_ranks(async);
#endif
  return single_rank();
}

// The device --device resolves to (the API opens the same one): its name, and whether it is a
// discrete GPU, which picks the defaults. Throws UsageError listing the devices when none fits.
vk::DeviceInfo resolve_device(const std::string& request) {
  const std::vector<vk::DeviceInfo> devices = vk::enumerate_devices();
  return devices[vk::select_device(devices, vk::device_request(request))];
}

void make_out_dir(DemoRanks& ranks, const std::string& dir) {
  std::error_code ec;
  if (ranks.rank() == 0) std::filesystem::create_directories(dir, ec);
  VKI_REQUIRE(ranks.all(!ec), UsageError,
              "--out " << dir << ": cannot create the directory"
                       << (ec ? ": " + ec.message() : std::string(" (on rank 0)")));
}

// Folds every rank's measurements into the slowest rank's.
void take_maximum(DemoRanks& ranks, DemoReport& r) {
  VisTotals& v = r.vis;
  std::vector<double> values = {r.wall_ms,
                                r.simulation_ms,
                                r.exchange_ms,
                                v.snapshot_ms,
                                v.prepare_ms,
                                v.render_ms,
                                v.composite_ms,
                                v.write_ms,
                                v.visualize_ms,
                                v.waited_ms,
                                v.bytes_sent,
                                v.bytes_received,
                                v.validation_messages,
                                v.first_frame_ms};
  ranks.max(values);
  double* fields[] = {&r.wall_ms,
                      &r.simulation_ms,
                      &r.exchange_ms,
                      &v.snapshot_ms,
                      &v.prepare_ms,
                      &v.render_ms,
                      &v.composite_ms,
                      &v.write_ms,
                      &v.visualize_ms,
                      &v.waited_ms,
                      &v.bytes_sent,
                      &v.bytes_received,
                      &v.validation_messages,
                      &v.first_frame_ms};
  for (size_t i = 0; i < values.size(); ++i) *fields[i] = values[i];
}

// The DEM on the CPU (every rank its slab), handing its arrays to the API at visualized steps.
void run_cpu_bed(const DemoPlan& plan, DemoRanks& ranks, DemoVisualizer& visualizer,
                 DemoProgress& progress, DemoReport& report) {
  std::optional<dem::Simulation> made;
  ranks.agree("setting up the DEM",
              attempt(ranks, [&] { made.emplace(plan.dem, ranks.domain(), plan.threads); }), "");
  dem::Simulation& simulation = *made;
  visualizer.visualize(simulation, 0);
  for (uint64_t step = 1; step <= plan.steps; ++step) {
    const Clock::time_point step_start = Clock::now();
    step_or_stop_all(ranks, [&] {
      injected_failure(plan, ranks.rank(), step, step);
      simulation.step();
    });
    report.simulation_ms += ms_since(step_start);
    if (step % plan.every == 0) visualizer.visualize(simulation, static_cast<int64_t>(step));
    progress.update(step, step / plan.every + 1);
  }
  report.exchange_ms = simulation.exchange_ms();
}

int run_demo(const DemoFlags& flags) {
  std::unique_ptr<DemoRanks> ranks = open_ranks(flags.async);
  DemoMachine machine;
#ifdef VKINSITU_HAVE_CUDA
  machine.cuda = ranks->all(cuda_machine());
#endif
  DemoFlags f = flags;
  vk::DeviceInfo device{};
  std::string error = attempt(*ranks, [&] {
#ifdef VKINSITU_HAVE_CUDA
    // The CUDA DEM and the GGG combine use the CUDA device current on this thread: one per
    // rank, by local rank; the zero-copy buffers need Vulkan to render on that same GPU.
    const bool cuda_dem = machine.cuda && wants_cuda(f, true);
    if (cuda_dem || (machine.cuda && f.pipeline == "ggg")) {
      const int cuda_device = cuda::bind_local_rank_device();
      if (cuda_dem) f.device = cuda_vulkan_device(f.device, cuda_device);
    }
#endif
    device = resolve_device(f.device);
  });
  machine.gpu = ranks->all(error.empty() && device.type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU);
  machine.device_name = device.name;
  machine.ranks_per_node = ranks->per_node();
  machine.ranks = ranks->size();
  DemoPlan plan;
  if (error.empty()) error = attempt(*ranks, [&] { plan = make_demo_plan(f, machine); });
  ranks->agree("the run", error, describe_run(plan));
  make_out_dir(*ranks, plan.out_dir);

  vkinsitu::Context context = ranks->open(plan.vis);
  DemoReport report;
  report.plan = &plan;
  report.ranks = ranks->size();
  {
    DemoVisualizer visualizer(context, *ranks, plan.async);
    DemoProgress progress(plan.steps, ranks->rank() == 0);
    const Clock::time_point start = Clock::now();
#ifdef VKINSITU_HAVE_CUDA
    if (plan.cuda)
      run_cuda_bed(plan, *ranks, context, visualizer, progress, report);
    else
#endif
      run_cpu_bed(plan, *ranks, visualizer, progress, report);
    visualizer.finish();
    context.finalize();  // collective; the last frame's file is complete once it returns
    report.wall_ms = ms_since(start);
    progress.finish(plan.steps / plan.every + 1);
    report.vis = visualizer.totals();
    take_maximum(*ranks, report);
    VKI_REQUIRE(report.vis.validation_messages == 0, Error,
                "the Vulkan validation layer reported " << report.vis.validation_messages
                                                        << " message(s); see above");
    if (ranks->rank() == 0)
      report.video =
          plan.video ? encode_video(visualizer.frames(), plan.out_dir) : "skipped (--no-video)";
  }
  if (ranks->rank() != 0) return 0;
  if (plan.json)
    std::cout << demo_json(report).dump(2) << "\n";
  else
    print_demo_table(report);
  return 0;
}

}  // namespace

Run add_demo_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "demo", "Run the DEM fluidized bed and visualize it in situ (mpirun -np P: distributed)");
  auto f = std::make_shared<DemoFlags>();
  cmd->add_option("--particles", f->particles,
                  "Particle count (default: 20000 on lavapipe, 200000 on a discrete GPU, "
                  "2000000 with --backend cuda)");
  cmd->add_option("--steps", f->steps, "DEM steps (default: 8000 on lavapipe, 3000 on a GPU)");
  cmd->add_option("--every", f->every,
                  "Visualize every K steps (default: 100 on lavapipe, 30 on a GPU)");
  cmd->add_option("--size", f->size, "Image size WIDTHxHEIGHT (default: 1024x1024, GPU 2048x2048)");
  cmd->add_option("--out", f->out, "Directory for the frames (created)")->capture_default_str();
  cmd->add_option("--device", f->device, "auto | gpu | cpu | INDEX (or VKINSITU_DEVICE)")
      ->capture_default_str();
  cmd->add_option(
      "--backend", f->backend,
      "DEM backend: cpu | cuda (default: cuda with a CUDA device and build and no --async, "
      "else cpu)");
  cmd->add_option("--threads", f->threads, "DEM threads per rank (default: the cores per rank)");
  cmd->add_option("--camera", f->camera, "eye=x,y,z:target=x,y,z:up=x,y,z:fov=DEG");
  cmd->add_option("--view", f->view,
                  "View fitted to the vessel: bed (default), iso, front, top, side");
  cmd->add_option("--shading", f->shading, "flat | lambert | phong")->capture_default_str();
  cmd->add_option("--scalar-range", f->scalar_range,
                  "Speed range of the colour map lo,hi in m/s (default: 0,0.5)");
  cmd->add_option("--strategy", f->strategy,
                  "Compositing under MPI: auto | direct-send | binary-tree | binary-swap | radix-k")
      ->capture_default_str();
  cmd->add_option("--codec", f->codec, "What travels: exact | sparse | compact")
      ->capture_default_str();
  cmd->add_option("--pipeline", f->pipeline, "auto | gcg | gcc | ggg (CUDA combine over cuda-ipc)")
      ->capture_default_str();
  cmd->add_flag("--async", f->async,
                "Render from a snapshot on a second thread while the simulation steps on");
  cmd->add_option("--write", f->write,
                  "background: encode PNGs on a writer thread while the DEM steps on; sync: in "
                  "the visualize call")
      ->capture_default_str();
  cmd->add_flag("--no-video", f->no_video, "Do not encode demo.mp4 even if ffmpeg is present");
  cmd->add_flag("--json", f->json, "Print the measurements as one JSON object");
  return [f]() { return run_demo(*f); };
}

}  // namespace vki::apps
