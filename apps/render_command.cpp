// `vkinsitu render`: one particle file (or generator) to one PNG, optionally with the depth and
// ID arrays, timed by stage. Every flag is checked and every output path is vetted before any
// work, and outputs are written atomically, so bad input never leaves a partial file behind.
// Under an MPI launcher each rank renders its share and the ranks composite sort-last
// (render_sort_last.cpp).
#include <cstdio>
#include <iostream>

#include "apps/commands.hpp"
#include "apps/render_flags.hpp"
#include "render/compute_rasterizer.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"
#ifdef VKINSITU_HAVE_MPI
#include "composite/mpi_transport.hpp"
#endif
#ifdef VKINSITU_HAVE_CUDA
#include "cuda_interop/cuda_devices.hpp"
#include "cuda_interop/gpu_transports.hpp"
#endif

namespace vki::apps {

#ifdef VKINSITU_HAVE_MPI
int run_render_sort_last(const RenderFlags& f);
#endif

PipelineChoice choose_pipeline(const RenderFlags& f) {
  const std::string& p = f.pipeline;
  VKI_REQUIRE(p.empty() || p == "ggg" || p == "gcg" || p == "gcc", UsageError,
              "--pipeline: expected ggg, gcg or gcc, got '" << p << "'");
  const bool gpu_transport = !f.transport.empty() && f.transport != "host-mpi";
  VKI_REQUIRE(p == "ggg" || !gpu_transport, UsageError,
              "--transport " << f.transport << " carries device memory: it needs --pipeline ggg");
  if (p.empty()) return {"host-mpi", f.combine};
  if (p == "gcc") return {"host-mpi", "cpu"};
  PipelineChoice choice{p == "gcg"            ? "host-mpi"
                        : f.transport.empty() ? "cuda-ipc"
                                              : f.transport,
                        "cuda"};
#ifdef VKINSITU_HAVE_CUDA
  VKI_REQUIRE(p == "gcg" || cuda::is_gpu_transport(choice.transport), UsageError,
              "--transport: expected " << cuda::gpu_transport_names()
                                       << " for --pipeline ggg, got '" << f.transport << "'");
  const cuda::CudaDevices found = cuda::cuda_devices();
  VKI_REQUIRE(!found.devices.empty(), UsageError,
              "--pipeline " << p << " combines with CUDA, which found no device: "
                            << found.unavailable_reason << " (--pipeline gcc needs none)");
#else
  throw UsageError("--pipeline " + p +
                   " combines with CUDA, and this vkinsitu was built without CUDA "
                   "(-DVKINSITU_CUDA=ON); --pipeline gcc needs none");
#endif
  return choice;
}

namespace {

int run_render(const RenderFlags& f) {
#ifdef VKINSITU_HAVE_MPI
  if (composite::launched_by_mpi()) return run_render_sort_last(f);
#endif
  Clock::time_point start = Clock::now();
  check_outputs(f);
  choose_pipeline(f);              // vetted on one rank too, though nothing is composited there
  parse_extent(f.size, "--size");  // before the load, which may be slow
  const RasterOptions options = raster_options(f);

  Clock::time_point load_start = Clock::now();
  Particles particles = load_input(f.particles, f.scalar_column);
  double load_ms = ms_since(load_start);
  const std::optional<Float32Precision> float32 = float32_precision(particles);
  warn_if_degraded(float32, f.particles);
  FrameRequest request = make_request(f, particles, particle_bounds(particles));

  vk::Context context(vk::ContextOptions{f.device});
  ComputeRasterizer rasterizer(context, options);
  Frame frame = rasterizer.render(particles, request);
  VKI_REQUIRE(context.validation_messages() == 0, Error,
              "the Vulkan validation layer reported " << context.validation_messages()
                                                      << " message(s); see above");
  double encode_ms = write_outputs(f.out, f.depth_out, f.id_out, frame);
  double total_ms = ms_since(start);
  if (f.json) {
    nlohmann::json j = frame_json(f.out, frame, context.info(), load_ms, encode_ms, total_ms);
    j["float32_input"] = float32_json(float32);
    std::cout << j.dump(2) << "\n";
  } else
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
  cmd->add_option("--renderer", f->renderer,
                  "compute: compute-shader rasterizer; graphics: vertex/fragment pipeline twin")
      ->capture_default_str();
  cmd->add_option("--screen-bins", f->screen_bins,
                  "auto | on | off: compute renderer reads particles sorted by screen bin (auto: "
                  "key images over 32 MiB, unless occlusion culled)")
      ->capture_default_str();
  cmd->add_option("--shared-tiles", f->shared_tiles,
                  "auto | on | off: binned frames draw in 64x64-pixel key tiles in shared memory "
                  "(auto: off)")
      ->capture_default_str();
  cmd->add_option("--deferred-shading", f->deferred_shading,
                  "auto | on | off: pass 1 writes particle indices, shaded once per pixel after "
                  "(auto: on)")
      ->capture_default_str();
  cmd->add_option("--occlusion-culling", f->occlusion_culling,
                  "auto | on | off: draw a sample first, then skip spheres wholly behind it "
                  "(auto: from 0.5 particles a pixel; on GPUs, keys over 32 MiB too)")
      ->capture_default_str();
  cmd->add_option("--quality", f->quality,
                  "exact: ray cast every sphere; fast: sub-pixel spheres as one-pixel splats")
      ->capture_default_str();
  cmd->add_option("--splat-below", f->splat_below,
                  "fast quality: splat spheres of projected radius below this many pixels")
      ->capture_default_str();
  cmd->add_option("--depth-out", f->depth_out, "Also write ray distances, float32 (H,W) .npy");
  cmd->add_option("--id-out", f->id_out, "Also write visible particle indices, int64 (H,W) .npy");
  cmd->add_option("--device", f->device, "auto | gpu | cpu | INDEX (or VKINSITU_DEVICE)")
      ->capture_default_str();
  cmd->add_option("--strategy", f->strategy,
                  "Compositing under MPI: auto | direct-send | binary-tree | binary-swap | radix-k")
      ->capture_default_str();
  cmd->add_option("--radix", f->radix, "radix-k factors, e.g. 4,2 (default: automatic, k ~ 8)");
  cmd->add_option("--codec", f->codec, "What travels: exact | sparse | compact")
      ->capture_default_str();
  cmd->add_option("--partition", f->partition,
                  "Each rank's share: slab-x | slab-y | slab-z | interleaved | random | none")
      ->capture_default_str();
  cmd->add_option("--gather", f->gather, "root: rank 0 writes the image; none: each rank its rows")
      ->capture_default_str();
  cmd->add_option("--combine", f->combine, "Combine backend: vulkan | cpu")->capture_default_str();
  cmd->add_option("--pipeline", f->pipeline,
                  "ggg: CUDA combine over a GPU transport; gcg: CUDA combine over host-mpi; "
                  "gcc: CPU combine over host-mpi (overrides --combine)");
  cmd->add_option("--transport", f->transport,
                  "GGG's transport: cuda-ipc (default) | nccl | cuda-aware-mpi");
  cmd->add_option("--placement", f->placement,
                  "Which rank plays which schedule rank: identity | auto (GPU pipelines: by "
                  "measured link bandwidth) | R0,R1,... (rank of schedule rank 0, 1, ...)")
      ->capture_default_str();
  cmd->add_flag("--json", f->json, "Print timings and counts as one JSON object");
  return [f]() { return run_render(*f); };
}

}  // namespace vki::apps
