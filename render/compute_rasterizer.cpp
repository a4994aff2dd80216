#include "render/compute_rasterizer.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "render/compute_rasterizer_passes.hpp"
#include "render/key.hpp"
#include "shaders/common/raster_params.glsl"
#include "shaders/spirv.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "vk/timestamps.hpp"

namespace vki {

using namespace raster_frame;

namespace {

struct DecodePush {
  uint64_t keys, rgba, depth;
  uint32_t pixels, background_rgba;
};

static_assert(sizeof(glsl::RasterCounters) == glsl::kRasterCountersBytes,
              "counter_slot() in raster.glsl strides kRasterCountersBytes");
static_assert(sizeof(glsl::RasterParams) == glsl::kRasterParamsBytes,
              "shade.comp finds a chunk's RasterParams kRasterParamsBytes apart");

constexpr uint32_t kShadeGroup = 256, kDecodeGroup = 256;

// With the survivor list, the marks and their two dilations, 16 bits each in one word a tile,
// then a coarse word for each of hiz_dilate.comp's workgroups (shaders/hiz_dilate.comp).
constexpr uint64_t kDilatedHizCopies = 2;

// The survivor list (survivor_list.glsl): a 16-byte header, then an index a sphere of the chunk.
uint64_t survivor_list_bytes(uint64_t chunk) { return 16 + chunk * sizeof(uint32_t); }

// The bins' tallies and cursors of a screen-bin sort (ScreenBins, raster.glsl).
constexpr uint64_t kScreenBinsBytes = 2 * glsl::kScreenBins * sizeof(uint32_t);

// Screen bins of `across` x `across` over the image.
void set_screen_bins(glsl::RasterParams& p, const FrameRequest& request, uint32_t across) {
  p.bins_x = p.bins_y = across;
  p.bin_width = (request.width + across - 1) / across;
  p.bin_height = (request.height + across - 1) / across;
}

bool use_deferred_shading(DeferredShading choice) { return choice != DeferredShading::Off; }

}  // namespace

ComputeRasterizer::ComputeRasterizer(vk::Context& context, RasterOptions options)
    : context_(context),
      options_(options),
      deferred_(use_deferred_shading(options.deferred_shading)),
      small_pass_(
          context.pipeline(shaders::rasterize_small(), sizeof(uint64_t), pass1_constants())),
      large_pass_(
          context.pipeline(shaders::rasterize_large(), sizeof(uint64_t), pass1_constants())),
      shade_pass_(context.pipeline(shaders::shade(), sizeof(uint64_t))),
      decode_pass_(context.pipeline(shaders::decode(), sizeof(DecodePush))),
      bin_count_pass_(context.pipeline(shaders::screen_bins_count(), sizeof(uint64_t))),
      bin_scan_pass_(context.pipeline(shaders::bin_scan(), sizeof(uint64_t))),
      bin_scatter_pass_(context.pipeline(shaders::screen_bins_scatter(), sizeof(uint64_t))),
      counters_(context, sizeof(glsl::RasterCounters) * glsl::kCounterSlots,
                vk::MemoryIntent::Readback),
      params_(context, sizeof(glsl::RasterParams), vk::MemoryIntent::Upload) {
  VKI_REQUIRE(options.screen_bins_x >= 1 && options.screen_bins_x <= glsl::kMaxScreenBinsX,
              UsageError,
              "--screen-bins-x: expected 1 to " << glsl::kMaxScreenBinsX << " bins across, got "
                                                << options.screen_bins_x);
  VKI_REQUIRE(
      options.marked_runs_every <= kMostMarkedRunsEvery, UsageError,
      "marked runs every " << options.marked_runs_every << ": at most " << kMostMarkedRunsEvery);
  VKI_REQUIRE(options.cull_streams <= kMostCullStreams, UsageError,
              "cull streams " << options.cull_streams << ": at most " << kMostCullStreams);
  VKI_REQUIRE(options.cull_batches <= kMostCullBatches, UsageError,
              "cull batches " << options.cull_batches << ": at most " << kMostCullBatches);
  VKI_REQUIRE(options.cull_parts <= kMostCullParts, UsageError,
              "cull parts " << options.cull_parts << ": at most " << kMostCullParts);
  if (options.renderer == Renderer::Graphics)
    graphics_pass_ = std::make_unique<GraphicsSpherePass>(context);
  const vk::DeviceInfo& info = context.info();
  if (info.shared_int64_atomics &&
      info.max_compute_shared_memory >= glsl::kBinTilePixels * sizeof(uint64_t))
    tile_pass_ = &context.pipeline(shaders::rasterize_tiles(), sizeof(uint64_t), pass1_constants());
  if (options.renderer == Renderer::Compute && options.occlusion_culling != OcclusionCulling::Off) {
    const OcclusionSurvivors survivors = options.occlusion_survivors;
    const bool list = survivors_listed(survivors, info);
    if (list) {
      const uint32_t asked = options.marked_runs_every;
      marked_runs_every_ = asked ? asked : kMarkedRunsEvery;
      history_sample_.runs_every = asked ? asked : kMarkedRunsAfterHistory;
      cull_streams_ = options.cull_streams ? options.cull_streams : kCullStreams;
      cull_batches_ = options.cull_batches ? options.cull_batches : kCullBatches;
      cull_parts_ = options.cull_parts ? options.cull_parts : kCullParts;
    }
    std::vector<uint32_t> occlusion = pass1_constants();
    occlusion.push_back(marked_runs_every_);    // kMarkedRunsEvery, id 5 (occluders.comp)
    occlusion.push_back(cull_streams_);         // kCullStreams, id 6 (rasterize_occluded_list.comp)
    occlusion.push_back(cull_batches_);         // kCullBatches, id 7 (rasterize_occluded_list.comp)
    occlusion.push_back(options.coarse_words);  // kCoarseWords, id 8 (common/hiz.glsl)
    occluded_pass_ =
        list ? &context.pipeline(shaders::rasterize_occluded_list(), sizeof(CullPush), occlusion,
                                 true)
             : &context.pipeline(shaders::rasterize_occluded(), sizeof(uint64_t), occlusion);
    occluders_pass_ = &context.pipeline(shaders::occluders(), sizeof(uint64_t), occlusion);
    const OccluderHistory history = options.occluder_history;
    if (history == OccluderHistory::On || (history == OccluderHistory::Auto && list)) {
      history_pass_ = &context.pipeline(shaders::occluder_history(), sizeof(uint64_t), occlusion);
      std::vector<uint32_t> after_history = occlusion;
      after_history.at(5) = history_sample_.runs_every;
      history_sample_.pass =
          &context.pipeline(shaders::occluders(), sizeof(uint64_t), std::move(after_history));
    }
    if (list) {
      survivors_pass_ =
          &context.pipeline(shaders::rasterize_survivors(), sizeof(uint64_t), pass1_constants());
      dilate_pass_ = &context.pipeline(shaders::hiz_dilate(), sizeof(uint64_t));
    }
    if (list && survivors != OcclusionSurvivors::List) {
      const std::vector<uint32_t> survivors{0, 0, 1};  // kBinSurvivors (screen_bins.glsl)
      survivor_count_pass_ =
          &context.pipeline(shaders::screen_bins_count(), sizeof(uint64_t), survivors);
      survivor_scatter_pass_ =
          &context.pipeline(shaders::screen_bins_scatter(), sizeof(uint64_t), survivors);
    }
  }
}

std::vector<uint32_t> ComputeRasterizer::pass1_constants() const {
  const bool cpu_device = context_.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  return {!deferred_, options_.early_depth_test, 0, 1, cpu_device};
}

bool shared_tiles_fit(uint32_t width, uint32_t height) {
  const uint64_t across = (uint64_t{width} + glsl::kBinTileSide - 1) / glsl::kBinTileSide;
  const uint64_t down = (uint64_t{height} + glsl::kBinTileSide - 1) / glsl::kBinTileSide;
  return across * down <= glsl::kScreenBins;
}

// The measured `auto` rules (render/raster_options.hpp, docs/performance.md). Shared tiles run
// only when asked for, in a binned frame, and occlusion culling never with them. Auto culling
// needs kAutoOcclusionCpuParticlesPerPixel particles a pixel on a CPU device; on a GPU
// kAutoOcclusionParticlesPerPixel and a key image too large for the cache, where the spheres it
// drops save scattered key traffic (an H100 frame whose keys stay in cache took 1.07x as long
// culled). Auto bins give a large key image locality, but not a culled frame, whose few
// survivors need none (1.23x faster unbinned): its survivor list is binned instead, where it is
// listed and the keys are as large. Auto pixel batches go to that frame too, whose scattered key
// reads miss the cache; where the keys stay in cache or in bins, the batches' idle lanes and
// registers cost more than they hide.
ComputeRasterizer::PassChoice ComputeRasterizer::choose_passes(const FrameRequest& request) const {
  PassChoice choice;
  if (graphics_pass_ || particle_count_ == 0) return choice;
  const bool large_keys =
      uint64_t{request.width} * request.height * sizeof(uint64_t) > kAutoBinnedKeyBytes;
  const bool auto_bins = options_.screen_bins == ScreenBins::Auto && large_keys;
  choice.tiles = (options_.screen_bins == ScreenBins::On || auto_bins) && tile_pass_ &&
                 options_.shared_tiles == SharedTiles::On &&
                 shared_tiles_fit(request.width, request.height);
  const bool cpu_device = context_.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  // occluded_pass_ exists only for the compute renderer, and not with --occlusion-culling off.
  const double per_pixel = double(particle_count_) / (double(request.width) * request.height);
  if (occluded_pass_ && !choice.tiles)
    choice.culled = options_.occlusion_culling == OcclusionCulling::On ||
                    (cpu_device ? per_pixel >= kAutoOcclusionCpuParticlesPerPixel
                                : per_pixel >= kAutoOcclusionParticlesPerPixel && large_keys);
  choice.binned =
      choice.tiles || options_.screen_bins == ScreenBins::On || (auto_bins && !choice.culled);
  // survivor_count_pass_ exists only where the list may be binned.
  choice.survivors_binned =
      choice.culled && survivor_count_pass_ &&
      (options_.occlusion_survivors == OcclusionSurvivors::Binned || large_keys);
  choice.pixels_batched =
      options_.pixel_batch == PixelBatch::On ||
      (options_.pixel_batch == PixelBatch::Auto && !cpu_device && choice.culled && large_keys);
  return choice;
}

const vk::ComputePipeline& ComputeRasterizer::pass1(const vk::ComputePipeline& pass,
                                                    const PassChoice& passes) const {
  if (!passes.pixels_batched) return pass;
  // The pass's own constants (occlusion culling's passes have more than pass1_constants), with
  // kPixelBatch (id 3) batching.
  std::vector<uint32_t> batched = pass.specialization();
  batched.at(3) = kBatchedPixels;
  return context_.pipeline(pass.spirv(), pass.push_constant_bytes(), std::move(batched));
}

// Occlusion culling's own buffers where it may run (hiz tiles, the occluder history, the
// survivor list), for the memory check of an upload of chunks of `chunk` particles.
uint64_t ComputeRasterizer::occlusion_bytes(const FrameRequest& request, uint64_t chunk) const {
  if (!occluded_pass_) return 0;
  const uint64_t history = history_pass_ ? history_bytes(request) : 0;
  const uint64_t list = survivors_pass_ ? survivor_list_bytes(chunk) : 0;
  const uint64_t order = survivor_count_pass_ ? kScreenBinsBytes + 2 * chunk * sizeof(uint32_t) : 0;
  return hiz_buffer_bytes(request) + history + list + order;
}

uint64_t ComputeRasterizer::hiz_buffer_bytes(const FrameRequest& request) const {
  if (!dilate_pass_) return hiz_bytes(request);
  return hiz_bytes(request) * kDilatedHizCopies + dilate_groups(request) * sizeof(uint32_t);
}

bool survivors_listed(OcclusionSurvivors survivors, const vk::DeviceInfo& device) {
  const bool full_subgroups = vk::full_subgroups_of(device, kSmallGroup);
  const bool asked =
      survivors == OcclusionSurvivors::List || survivors == OcclusionSurvivors::Binned;
  VKI_REQUIRE(!asked || full_subgroups, UsageError,
              "--occlusion-survivors "
                  << (survivors == OcclusionSurvivors::List ? "list" : "binned")
                  << ": the device cannot require full subgroups of " << kSmallGroup
                  << " invocations (subgroup size " << device.subgroup_size
                  << ", computeFullSubgroups " << (device.compute_full_subgroups ? "on" : "off")
                  << "); use workgroup");
  return asked || (survivors == OcclusionSurvivors::Auto &&
                   device.type != VK_PHYSICAL_DEVICE_TYPE_CPU && full_subgroups);
}

uint64_t bin_groups(uint64_t items) {
  const uint32_t per_group = glsl::bin_group_items(static_cast<uint32_t>(items));
  return (items + per_group - 1) / per_group;
}

// Below kBinGroups x kMostBinGroupItems items the groups take enough each to stay at most
// kBinGroups (and at most one per kLeastBinGroupItems); past it they take the most each.
uint64_t most_bin_groups(uint64_t capacity) {
  const uint64_t at_most = (capacity + glsl::kMostBinGroupItems - 1) / glsl::kMostBinGroupItems;
  const uint64_t at_least = (capacity + glsl::kLeastBinGroupItems - 1) / glsl::kLeastBinGroupItems;
  return std::max(at_most, std::min<uint64_t>(glsl::kBinGroups, at_least));
}

// By default, room for 16 screens' worth of tiles (at least 16384 items). Past that the
// whole-particle list takes over, which is still correct, only less evenly spread.
uint32_t ComputeRasterizer::large_tile_capacity(const FrameRequest& request) const {
  if (options_.large_tile_capacity) return options_.large_tile_capacity;
  const uint64_t pixels = uint64_t{request.width} * request.height;
  return static_cast<uint32_t>(std::max<uint64_t>(16384, pixels / 256));
}

void ComputeRasterizer::render_keys(const FrameRequest& request, Payload payload, Frame& frame) {
  const CameraBasis basis = camera_basis(request.camera, request.width, request.height);
  auto [scalar_lo, scalar_hi] = scalar_range_;
  glsl::RasterParams p{};
  p.keys = keys_.address();
  p.large_tiles = large_tiles_.address();
  p.large_list = large_list_.address();
  p.counters = counters_.address();
  p.origin = origin_;
  p.tan_x = static_cast<float>(basis.tan_x);
  p.tan_y = static_cast<float>(basis.tan_y);
  p.right = glm::vec3(basis.right);
  p.up = glm::vec3(basis.up);
  p.forward = glm::vec3(basis.forward);
  p.width = request.width;
  p.height = request.height;
  const bool deferred = payload == Payload::Color && deferred_;
  p.payload = deferred ? glsl::kPayloadIndex : static_cast<uint32_t>(payload);
  p.chunks = static_cast<uint32_t>(chunks_.size());
  p.shading = static_cast<uint32_t>(request.style.shading);
  p.color_by = static_cast<uint32_t>(request.style.color_by);
  p.uniform_rgba = request.style.uniform_rgba;
  p.scalar_min = static_cast<float>(scalar_lo);
  p.scalar_inv_range =
      scalar_hi > scalar_lo ? static_cast<float>(1.0 / (scalar_hi - scalar_lo)) : 0.0f;
  p.large_threshold = options_.large_threshold;
  p.large_tile_capacity = large_tile_capacity(request);
  p.splat_below =
      request.quality == Quality::Fast ? static_cast<float>(request.splat_below_px) : 0.0f;
  p.pixels_per_tan = static_cast<float>(request.height / (2.0 * basis.tan_y));
  const PassChoice passes = choose_passes(request);
  const auto [binned, tiles, occlusion, survivors_binned, pixels_batched] = passes;
  if (binned) {
    vk::reserve(context_, order_, largest_chunk_ * sizeof(uint32_t), vk::MemoryIntent::DeviceLocal);
    vk::reserve(context_, bin_of_, largest_chunk_ * sizeof(uint32_t),
                vk::MemoryIntent::DeviceLocal);
    vk::reserve(context_, bins_, kScreenBinsBytes, vk::MemoryIntent::DeviceLocal);
    p.order = order_.address();
    p.bin_of = bin_of_.address();
    p.bins = bins_.address();
    if (tiles) {
      vk::reserve(context_, segments_, 16 + segment_capacity(largest_chunk_) * 16,
                  vk::MemoryIntent::DeviceLocal);
      p.segments = segments_.address();
      p.bin_width = p.bin_height = glsl::kBinTileSide;
      p.bins_x = (request.width + p.bin_width - 1) / p.bin_width;
      p.bins_y = (request.height + p.bin_height - 1) / p.bin_height;
    } else {
      set_screen_bins(p, request, options_.screen_bins_x);
    }
  }
  if (occlusion) {
    p.hiz_blocks_x = hiz_blocks_x(request);
    vk::reserve(context_, hiz_, hiz_buffer_bytes(request), vk::MemoryIntent::DeviceLocal);
    p.hiz = hiz_.address();
    if (history_pass_) {  // read by every culled frame, written by the shading of colour frames
      vk::reserve(context_, history_, history_bytes(request), vk::MemoryIntent::DeviceLocal);
      p.history = history_.address();
    }
    if (survivors_pass_) {
      vk::reserve(context_, survivors_, survivor_list_bytes(largest_chunk_),
                  vk::MemoryIntent::DeviceLocal);
      p.survivors = survivors_.address();
    }
    if (survivors_binned) {
      const uint64_t slots_bytes = largest_chunk_ * sizeof(uint32_t);
      vk::reserve(context_, survivor_bin_of_, slots_bytes, vk::MemoryIntent::DeviceLocal);
      vk::reserve(context_, survivor_bins_, kScreenBinsBytes, vk::MemoryIntent::DeviceLocal);
      vk::reserve(context_, survivor_order_, slots_bytes, vk::MemoryIntent::DeviceLocal);
      // The rest of pass 1 stores each footprint's bin as it lists it (the same bins as the
      // particles' where those are binned too).
      p.survivor_bin_of = survivor_bin_of_.address();
      set_screen_bins(p, request, options_.screen_bins_x);
    }
  }
  frame.screen_binned = binned;
  frame.shared_tiles = tiles;
  frame.occlusion_culled = occlusion;
  frame.survivors_binned = survivors_binned;
  frame.pixels_batched = pixels_batched;
  if (payload == Payload::Color) frame.deferred_shading = deferred;
  // A slot per chunk (what shade.comp and the large pass read), then with occlusion culling on
  // GPUs each chunk's survivor list's.
  const size_t chunks = chunks_.size();
  const size_t slots_per_chunk = occlusion && survivors_pass_ ? 2 : 1;
  vk::reserve(context_, params_, slots_per_chunk * chunks * sizeof p, vk::MemoryIntent::Upload);
  for (size_t c = 0; c < chunks; ++c) {
    const Chunk& chunk = chunks_[c];
    p.spheres = chunk.spheres;
    p.scalars = request.style.color_by == ColorBy::Scalar ? chunk.scalars : 0;
    p.ids = chunk.ids;
    p.count = static_cast<uint32_t>(chunk.count);
    p.first_index = static_cast<uint32_t>(chunk.first);
    std::byte* slots = static_cast<std::byte*>(params_.mapped());
    p.occlusion_pass = occlusion ? glsl::kOcclusionCulled : glsl::kOcclusionAll;
    std::memcpy(slots + c * sizeof p, &p, sizeof p);
    if (occlusion && survivors_pass_) {
      // The survivor list's passes: its sort into screen bins, and its drawing, in the binned
      // order or in the list's own.
      glsl::RasterParams q = p;
      q.order = survivors_binned ? survivor_order_.address() : 0;
      q.bins = survivors_binned ? survivor_bins_.address() : 0;
      q.bin_of = p.survivor_bin_of;
      q.segments = 0;
      std::memcpy(slots + (chunks + c) * sizeof q, &q, sizeof q);
    }
  }

  // Timestamps: 0 and `rastered` bracket the raster passes (record_raster, the chunks' own
  // between them), `last` ends the deferred shading after them.
  const uint32_t rastered = chunk_stamp(chunks_.size(), kBinsStart), last = rastered + 1;
  vk::Timestamps timestamps(context_, last + 1);
  frame.occluder_history = frame.occluder_history || (p.history && marks_history(request));
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    timestamps.reset(cb);
    timestamps.write(cb, 0);
    record_raster(cb, request, passes, timestamps);
    timestamps.write(cb, rastered);
    if (deferred) {
      const uint64_t params = params_.address();
      const uint64_t pixels = uint64_t{request.width} * request.height;
      vk::Grid grid = vk::grid_for((pixels + kShadeGroup - 1) / kShadeGroup,
                                   context_.info().max_compute_work_group_count[0]);
      shade_pass_.dispatch(cb, &params, grid.x, grid.y);
      keys_written_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    }
    timestamps.write(cb, last);
  });
  if (p.history && deferred) {
    history_width_ = request.width;
    history_height_ = request.height;
  }
  if (!frame.timings.render_ms) {
    frame.timings.render_ms = timestamps.elapsed_ms(0, last);
    if (deferred) frame.timings.shading_ms = timestamps.elapsed_ms(rastered, last);
    const auto over_chunks = [&](ChunkStamp from, ChunkStamp to) {
      std::optional<double> sum;
      for (size_t c = 0; c < chunks_.size(); ++c)
        if (auto ms = timestamps.elapsed_ms(chunk_stamp(c, from), chunk_stamp(c, to)))
          sum = sum.value_or(0) + *ms;
      return sum;
    };
    if (binned) frame.timings.binning_ms = over_chunks(kBinsStart, kBinsEnd);
    if (occlusion) {
      frame.timings.occluders_ms = over_chunks(kMarksStart, kCullStart);
      frame.timings.occlusion_cull_ms = over_chunks(kCullStart, kCullEnd);
    }
    if (occlusion && survivors_pass_)
      frame.timings.occlusion_survivors_ms = over_chunks(kCullEnd, kSurvivorsEnd);
    if (survivors_binned)
      frame.timings.survivor_binning_ms = over_chunks(kCullEnd, kSurvivorBinsEnd);
  }
  glsl::RasterCounters slots[glsl::kCounterSlots], counters{};
  std::memcpy(slots, counters_.mapped(), sizeof slots);
  for (const glsl::RasterCounters& c : slots) {
    counters.skipped += c.skipped;
    counters.culled += c.culled;
    counters.large += c.large;
    counters.splats += c.splats;
    counters.occluded += c.occluded;
  }
  frame.counts.skipped = counters.skipped;
  frame.counts.culled = counters.culled;
  frame.counts.large = counters.large;
  frame.counts.splats = counters.splats;
  frame.counts.occluded = counters.occluded;
}

void ComputeRasterizer::resolve(const FrameRequest& request, Frame& frame, Readback rgba) {
  const uint64_t pixels = uint64_t{request.width} * request.height;
  if (request.want_rgba)
    vk::reserve(context_, rgba_, pixels * sizeof(uint32_t), vk::MemoryIntent::DeviceLocal);
  if (request.want_depth)
    vk::reserve(context_, depth_, pixels * sizeof(float), vk::MemoryIntent::DeviceLocal);
  DecodePush push{keys_.address(), request.want_rgba ? rgba_.address() : 0,
                  request.want_depth ? depth_.address() : 0, static_cast<uint32_t>(pixels),
                  request.style.background_rgba};
  vk::Grid grid = vk::grid_for((pixels + kDecodeGroup - 1) / kDecodeGroup,
                               context_.info().max_compute_work_group_count[0]);
  vk::Timestamps timestamps(context_, 2);
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    timestamps.reset(cb);
    timestamps.write(cb, 0);
    decode_pass_.dispatch(cb, &push, grid.x, grid.y);
    timestamps.write(cb, 1);
    vk::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
  frame.timings.resolve_ms = timestamps.elapsed_ms(0, 1);
  resolved_pixels_ = request.want_rgba ? pixels : 0;
  Clock::time_point start = Clock::now();
  if (request.want_rgba && rgba == Readback::Now) read_rgba(frame.rgba);
  if (request.want_depth) {
    frame.depth.resize(pixels);
    depth_.read(std::as_writable_bytes(std::span(frame.depth)), readback_);
  }
  frame.timings.readback_ms += ms_since(start);
}

void ComputeRasterizer::read_rgba(std::vector<uint32_t>& rgba) {
  VKI_REQUIRE(resolved_pixels_ > 0, Error, "read_rgba: no frame was resolved with RGBA");
  rgba.resize(resolved_pixels_);
  rgba_.read(std::as_writable_bytes(std::span(rgba)), readback_);
}

void ComputeRasterizer::read_ids(Frame& frame) {
  Clock::time_point start = Clock::now();
  const uint64_t pixels = uint64_t{frame.width} * frame.height;
  // The keys land in the ID image itself (8 bytes each) and become IDs in place: no
  // frame-sized temporary.
  frame.ids.resize(pixels);
  keys_.read(std::as_writable_bytes(std::span(frame.ids)), readback_);
  for (int64_t& id : frame.ids) {
    const uint64_t key = std::bit_cast<uint64_t>(id);
    id = key == kBackgroundKey ? -1 : int64_t{key_payload(key)};
  }
  frame.timings.readback_ms += ms_since(start);
}

Frame ComputeRasterizer::render(const Particles& particles, const FrameRequest& request) {
  Clock::time_point start = Clock::now();
  Frame frame;
  upload(particles, request, frame);
  if (request.want_rgba || request.want_depth) {
    render_keys(request, Payload::Color, frame);
    resolve(request, frame);
  }
  if (request.want_ids) {
    render_keys(request, Payload::Id, frame);
    read_ids(frame);
  }
  frame.timings.total_ms = ms_since(start);
  return frame;
}

}  // namespace vki
