// `mpirun -np P vkinsitu render ...`: every rank reads the input (or its own file, when the
// --particles path contains {rank}), keeps its share by --partition, renders it, and the ranks
// composite sort-last; rank 0 writes the image (--gather root) or each rank writes its rows
// (--gather none: OUT.rows<B>-<E>.png holding rows [B, E)). Each step that precedes an exchange is
// agreed on by all ranks first, so one rank's bad input is a clear error on every rank, never a
// hang.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numeric>

#include "apps/render_flags.hpp"
#include "composite/mpi_transport.hpp"
#include "composite/partition.hpp"
#include "composite/placed_transport.hpp"
#include "composite/scene_summary.hpp"
#include "composite/sort_last.hpp"
#include "composite/topology.hpp"
#include "util/error.hpp"
#include "util/parse.hpp"
#ifdef VKINSITU_HAVE_CUDA
#include "cuda_interop/cuda_compositor.hpp"
#include "cuda_interop/gpu_transports.hpp"
#include "cuda_interop/link_bandwidth.hpp"
#include "cuda_interop/vulkan_device.hpp"
#endif

namespace vki::apps {
namespace {

using namespace composite;

std::string replace_rank(std::string text, int rank) {
  for (size_t at; (at = text.find("{rank}")) != std::string::npos;)
    text.replace(at, 6, std::to_string(rank));
  return text;
}

// A tile is named by the rows it holds, [begin, end): OUT.rows<begin>-<end>.png. Rank order is
// not row order (binary swap), so the name is what lets tiles be put back together.
std::string tile_path(const std::string& path, Region rows) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + ".rows" + std::to_string(rows.row_begin) + "-" +
                             std::to_string(rows.row_end) + p.extension().string()))
      .string();
}

// `--placement`: the rank that plays each schedule rank. identity and auto (filled in from the
// measured links later) start as 0, 1, ...; a list must be a permutation of the ranks.
std::vector<int> parse_placement(const std::string& text, int ranks) {
  std::vector<int> placement(static_cast<size_t>(ranks));
  std::iota(placement.begin(), placement.end(), 0);
  if (text == "identity" || text == "auto") return placement;
  const std::vector<std::string_view> parts = split(text, ',');
  VKI_REQUIRE(parts.size() == placement.size(), UsageError,
              "--placement " << text << ": " << parts.size() << " ranks listed for " << ranks
                             << " (or identity, auto)");
  std::vector<bool> seen(placement.size(), false);
  for (size_t i = 0; i < parts.size(); ++i) {
    const uint64_t r = parse_u64(parts[i], "--placement");
    VKI_REQUIRE(r < placement.size() && !seen[r], UsageError,
                "--placement " << text << ": not a permutation of the ranks 0.." << ranks - 1);
    seen[r] = true;
    placement[i] = static_cast<int>(r);
  }
  return placement;
}

#ifdef VKINSITU_HAVE_CUDA
// The CUDA combine shares the rendered keys with this rank's CUDA device: Vulkan must render there.
void require_vulkan_on_cuda_device(const vk::Context& context, const std::string& pipeline,
                                   int device) {
  const std::string mismatch = cuda::vulkan_device_mismatch(context.info(), device);
  VKI_REQUIRE(mismatch.empty(), UsageError,
              "--pipeline " << pipeline << ": " << mismatch << ": choose it with --device "
                            << cuda::vulkan_device_request(device));
}
#endif

nlohmann::json composite_json(const SortLastFrame& out, const RenderFlags& f,
                              const PipelineChoice& pipeline, int ranks) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const RoundStats& r : out.color.rounds)
    rounds.push_back({{"ms", r.ms},
                      {"combine_ms", r.combine_ms},
                      {"bytes_sent", r.bytes_sent},
                      {"bytes_received", r.bytes_received},
                      {"empty_messages", r.empty_messages_sent},
                      {"pixels_combined", r.pixels_combined}});
  nlohmann::json per_rank = nlohmann::json::array();
  for (const RankReport& r : out.ranks)
    per_rank.push_back({{"input", r.counts.input},
                        {"in_view", r.counts.in_view()},
                        {"render_ms", r.render_ms},
                        {"composite_ms", r.composite_ms},
                        {"bytes_sent", r.bytes_sent},
                        {"bytes_received", r.bytes_received}});
  return {{"ranks", ranks},
          {"pipeline", f.pipeline},
          {"transport", pipeline.transport},
          {"strategy", f.strategy},
          {"strategy_run", strategy_name(out.color.strategy)},
          {"codec", f.codec},
          {"partition", f.partition},
          {"combine", pipeline.combine},
          {"gather", f.gather},
          {"color_ms", out.color.total_ms},
          {"ids_ms", out.ids.total_ms},
          {"rounds_rank0", rounds},
          {"per_rank", per_rank}};
}

int run(Transport& t, const RenderFlags& f) {
  Clock::time_point start = Clock::now();
  const int rank = t.rank(), ranks = t.size();
  // Before `options`, so that it outlives the CUDA compositor's key buffer it shares.
  std::unique_ptr<vk::Context> context;
  SortLastOptions options;
  Partition partition = Partition::None;
  PipelineChoice pipeline;
  collectively(t, "checking the flags", [&] {
    check_outputs(f);
    options.composite.strategy = parse_strategy(f.strategy);
    if (!f.radix.empty()) options.composite.strategy_options.radix = parse_radix(f.radix);
    options.composite.codec = parse_codec(f.codec);
    VKI_REQUIRE(f.gather == "root" || f.gather == "none", UsageError,
                "--gather: expected root or none, got '" << f.gather << "'");
    options.composite.gather = f.gather == "root";
    pipeline = choose_pipeline(f);
    if (pipeline.combine != "cuda") options.backend = parse_combine_backend(pipeline.combine);
    partition = f.particles.find("{rank}") != std::string::npos ? Partition::None
                                                                : parse_partition(f.partition);
    parse_placement(f.placement, ranks);
    VKI_REQUIRE(f.placement != "auto" || pipeline.combine == "cuda", UsageError,
                "--placement auto measures the links between GPUs: it needs --pipeline ggg or gcg");
    // A bad strategy/radix for this rank count is a flag error too: find it now.
    make_schedule(options.composite.strategy, ranks, rank, 1, options.composite.strategy_options);
  });

  agree_same(t, "--pipeline and --transport", pipeline.transport + " " + pipeline.combine);

  Clock::time_point load_start = Clock::now();
  Particles loaded;
  collectively(t, "reading --particles",
               [&] { loaded = load_input(replace_rank(f.particles, rank), f.scalar_column); });
  double load_ms = ms_since(load_start);
  // One collective agrees on the whole scene: bounds, colour vote and range, float32 rounding
  // and numbering, so every rank frames, colours and numbers it the same.
  const SceneSummary scene = summarize_scene(t, loaded);
  // One warning, for the coarsest rank: with one input file every rank has the same rounding.
  if (rank == 0) warn_if_degraded(scene.float32, replace_rank(f.particles, scene.float32_rank));
  FrameRequest request;
  collectively(t, "reading the render flags", [&] {
    // Per-rank inputs are numbered rank after rank (below).
    if (partition == Partition::None) require_32bit_numbering(scene);
    request = make_request(f, loaded, scene.bounds);
    resolve_colors(request.style, f.color_by == "auto", scene);
  });
  // Before any exchange that depends on them, the ranks must mean the same frame.
  agree_same(t, "the frame settings", frame_settings(request, options));
  Particles share = take_share(loaded, partition, rank, ranks);
  if (partition == Partition::None) {
    // Per-rank inputs: number the particles globally, rank after rank.
    share.global_index.resize(share.size());
    std::iota(share.global_index.begin(), share.global_index.end(),
              static_cast<uint32_t>(scene.first_index));
  }

  std::unique_ptr<ComputeRasterizer> rasterizer;
  std::string device_request = f.device;
  [[maybe_unused]] int cuda_device = 0;
#ifdef VKINSITU_HAVE_CUDA
  if (pipeline.combine == "cuda") {
    // One rank per GPU by local rank; Vulkan then renders on the GPU of the same UUID.
    collectively(t, "binding ranks to CUDA devices", [&] {
      cuda_device = cuda::bind_local_rank_device();
      if (device_request == "auto" || device_request == "gpu")
        device_request = cuda::vulkan_device_request(cuda_device);
    });
  }
#endif
  collectively(t, "opening the Vulkan device", [&] {
    context = std::make_unique<vk::Context>(vk::ContextOptions{device_request});
    rasterizer = std::make_unique<ComputeRasterizer>(*context, raster_options(f));
  });
  std::unique_ptr<Transport> gpu_transport;
#ifdef VKINSITU_HAVE_CUDA
  if (pipeline.combine == "cuda") {
    collectively(t, "matching the Vulkan device to CUDA",
                 [&] { require_vulkan_on_cuda_device(*context, f.pipeline, cuda_device); });
    options.compositor = cuda::cuda_compositor(*context);
  }
  if (pipeline.transport != "host-mpi")
    gpu_transport = cuda::open_gpu_transport(pipeline.transport, t);
#endif
  Transport& messaging = gpu_transport ? *gpu_transport : t;
  std::vector<int> placement = parse_placement(f.placement, ranks);
#ifdef VKINSITU_HAVE_CUDA
  if (f.placement == "auto") {
    const LinkBandwidth links = cuda::measure_link_bandwidth(t, cuda_device);
    placement = best_placement(
        {options.composite.strategy, options.composite.strategy_options, ranks, request.width,
         request.height, options.composite.codec == Codec::Compact ? 4u : 8u},
        links);
  }
#endif
  PlacedTransport composite_transport(messaging, placement);
  SortLastWorkspace workspace;  // one frame: nothing to keep it for
  SortLastFrame out = render_sort_last(composite_transport, *context, *rasterizer, share, request,
                                       options, workspace);
  collectively(t, "the Vulkan validation layer", [&] {
    VKI_REQUIRE(context->validation_messages() == 0, Error,
                context->validation_messages() << " validation message(s); see above");
  });

  double encode_ms = 0;
  const bool root = composite_transport.rank() == 0;  // schedule rank 0, wherever it is placed
  const bool writes = options.composite.gather ? root : !out.final_region.empty();
  std::string out_path = options.composite.gather ? f.out : tile_path(f.out, out.final_region);
  collectively(t, "writing the outputs", [&] {
    if (!writes) return;
    encode_ms = options.composite.gather
                    ? write_outputs(f.out, f.depth_out, f.id_out, out.frame)
                    : write_outputs(out_path, tile_path(f.depth_out, out.final_region),
                                    tile_path(f.id_out, out.final_region), out.frame,
                                    out.final_region.row_begin, out.final_region.rows());
  });
  if (!root) return 0;
  Frame summary = out.frame;
  summary.counts = out.totals;
  double total_ms = ms_since(start);
  if (f.json) {
    nlohmann::json j = frame_json(out_path, summary, context->info(), load_ms, encode_ms, total_ms);
    j["float32_input"] = float32_json(scene.float32);
    j["composite"] = composite_json(out, f, pipeline, ranks);
    std::cout << j.dump(2) << "\n";
  } else {
    print_summary(f, summary, context->info(), load_ms, encode_ms, total_ms);
    std::printf(
        "composite: %d ranks, %s, %s codec, %s combine over %s, %.2f ms (colour) + %.2f ms "
        "(ids)\n",
        ranks, f.strategy.c_str(), f.codec.c_str(), pipeline.combine.c_str(),
        pipeline.transport.c_str(), out.color.total_ms, out.ids.total_ms);
  }
  return 0;
}

}  // namespace

int run_render_sort_last(const RenderFlags& f) {
  MpiSession session;
  std::unique_ptr<Transport> transport = make_mpi_transport();
  try {
    return run(*transport, f);
  } catch (const CollectiveError&) {
    throw;  // every rank throws the same: ordinary exit on all of them
  } catch (const std::exception& e) {
    // An error not agreed with the other ranks: they may wait for this one forever.
    std::fprintf(stderr, "vkinsitu: rank %d failed: %s\n", transport->rank(), e.what());
    MpiSession::abort(1);
  }
}

}  // namespace vki::apps
