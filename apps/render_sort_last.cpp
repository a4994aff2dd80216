// `mpirun -np P vkinsitu render ...`: every rank reads the input (or its own file, when the
// --particles path contains {rank}), keeps its share by --partition, renders it, and the ranks
// composite sort-last; rank 0 writes the image (--gather root) or each rank writes its rows
// (--gather none: OUT.rows<B>-<E>.png holding rows [B, E)). Each step that precedes an exchange is
// agreed on by all ranks first, so one rank's bad input is a clear error on every rank, never a
// hang.
#include <cstdio>
#include <filesystem>
#include <glm/common.hpp>
#include <iostream>
#include <numeric>
#include <sstream>

#include "apps/render_flags.hpp"
#include "composite/mpi_transport.hpp"
#include "composite/partition.hpp"
#include "composite/placed_transport.hpp"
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

// The union of every rank's particle bounds: what the camera fit sees is the whole scene.
Bounds global_bounds(Transport& transport, const Particles& mine) {
  Bounds b = particle_bounds(mine);
  char text[200];
  std::snprintf(text, sizeof text, "%d %a %a %a %a %a %a", b.empty ? 1 : 0, b.lo.x, b.lo.y, b.lo.z,
                b.hi.x, b.hi.y, b.hi.z);
  Bounds all;
  for (const std::string& value : transport.all_gather(text)) {
    int empty = 1;
    Bounds r;
    std::sscanf(value.c_str(), "%d %la %la %la %la %la %la", &empty, &r.lo.x, &r.lo.y, &r.lo.z,
                &r.hi.x, &r.hi.y, &r.hi.z);
    if (empty) continue;
    all.lo = all.empty ? r.lo : glm::min(all.lo, r.lo);
    all.hi = all.empty ? r.hi : glm::max(all.hi, r.hi);
    all.empty = false;
  }
  return all;
}

// The float32 rounding of the rank whose step is the coarsest against its spheres, and that
// rank: what the image lost is bounded by the worst share.
std::pair<std::optional<Float32Precision>, int> coarsest_float32(
    Transport& transport, const std::optional<Float32Precision>& mine) {
  char text[100] = "none";
  if (mine)
    std::snprintf(text, sizeof text, "%a %a %a", mine->largest_coordinate, mine->position_step,
                  mine->mean_radius);
  std::optional<Float32Precision> worst;
  int worst_rank = 0, rank = 0;
  for (const std::string& value : transport.all_gather(text)) {
    Float32Precision p;
    if (std::sscanf(value.c_str(), "%la %la %la", &p.largest_coordinate, &p.position_step,
                    &p.mean_radius) == 3 &&
        p.coarser_than(worst))
      worst = p, worst_rank = rank;
    ++rank;
  }
  return {worst, worst_rank};
}

// `--color-by auto` decided once for all ranks: scalar only if every rank that holds particles
// has a scalar (ranks with none abstain), so ranks cannot colour the same scene differently.
std::string agree_color_by(Transport& transport, const std::string& flag, const Particles& mine) {
  if (flag != "auto") return flag;
  bool any = false, all = true;
  for (const std::string& v : transport.all_gather(mine.size() == 0    ? "-"
                                                   : mine.has_scalar() ? "1"
                                                                       : "0")) {
    if (v == "-") continue;
    any = true;
    all = all && v == "1";
  }
  return any && all ? "scalar" : "uniform";
}

// The colour-map range over every rank's scalars, unless --scalar-range gives one.
void agree_scalar_range(Transport& transport, const Particles& mine, FrameRequest& request) {
  if (request.style.scalar_range || request.style.color_by != ColorBy::Scalar) return;
  auto [lo, hi] = scalar_range(request.style, mine);
  if (!mine.has_scalar()) lo = INFINITY, hi = -INFINITY;
  char text[80];
  std::snprintf(text, sizeof text, "%a %a", lo, hi);
  double all_lo = INFINITY, all_hi = -INFINITY;
  for (const std::string& value : transport.all_gather(text)) {
    double a = 0, b = 0;
    std::sscanf(value.c_str(), "%la %la", &a, &b);
    all_lo = std::min(all_lo, a);
    all_hi = std::max(all_hi, b);
  }
  request.style.scalar_range = all_lo <= all_hi ? std::pair{all_lo, all_hi} : std::pair{0.0, 1.0};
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
  // One warning, for the coarsest rank: with one input file every rank has the same rounding.
  const auto [float32, float32_rank] = coarsest_float32(t, float32_precision(loaded));
  if (rank == 0) warn_if_degraded(float32, replace_rank(f.particles, float32_rank));
  Bounds bounds = global_bounds(t, loaded);
  FrameRequest request;
  RenderFlags resolved = f;
  resolved.color_by = agree_color_by(t, f.color_by, loaded);
  collectively(t, "reading the render flags",
               [&] { request = make_request(resolved, loaded, bounds); });
  // Before any exchange that depends on them, the ranks must mean the same frame.
  agree_same(t, "the frame settings", frame_settings(request, options));
  agree_scalar_range(t, loaded, request);
  Particles share = take_share(loaded, partition, rank, ranks);
  if (partition == Partition::None) {
    // Per-rank inputs: number the particles globally, rank after rank.
    std::vector<std::string> counts = t.all_gather(std::to_string(share.size()));
    uint64_t offset = 0;
    for (int r = 0; r < rank; ++r) offset += std::stoull(counts[r]);
    share.global_index.resize(share.size());
    for (size_t i = 0; i < share.size(); ++i)
      share.global_index[i] = static_cast<uint32_t>(offset + i);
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
  SortLastFrame out =
      render_sort_last(composite_transport, *context, *rasterizer, share, request, options);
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
    j["float32_input"] = float32_json(float32);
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
