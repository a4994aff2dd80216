#include "render/compute_rasterizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "render/key.hpp"
#include "shaders/common/raster_params.glsl"
#include "shaders/spirv.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/parallel.hpp"
#include "vk/timestamps.hpp"

namespace vki {
namespace {

struct DecodePush {
  uint64_t keys, rgba, depth;
  uint32_t pixels, background_rgba;
};

static_assert(sizeof(glsl::RasterCounters) == 16, "counter_slot() in raster.glsl strides 16 bytes");

constexpr uint32_t kSmallGroup = 128, kLargeGroup = 256, kDecodeGroup = 256;

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

// Grows `buffer` to hold at least `bytes`; contents are not kept.
void reserve(vk::Context& context, vk::Buffer& buffer, uint64_t bytes, vk::MemoryIntent intent) {
  if (!buffer || buffer.size() < bytes) buffer = vk::Buffer(context, bytes, intent);
}

}  // namespace

ComputeRasterizer::ComputeRasterizer(vk::Context& context, RasterOptions options)
    : context_(context),
      options_(options),
      small_pass_(context.pipeline(shaders::rasterize_small(), sizeof(uint64_t))),
      large_pass_(context.pipeline(shaders::rasterize_large(), sizeof(uint64_t))),
      decode_pass_(context.pipeline(shaders::decode(), sizeof(DecodePush))),
      counters_(context, sizeof(glsl::RasterCounters) * glsl::kCounterSlots,
                vk::MemoryIntent::Readback),
      params_(context, sizeof(glsl::RasterParams), vk::MemoryIntent::Upload) {
  if (options.renderer == Renderer::Graphics)
    graphics_pass_ = std::make_unique<GraphicsSpherePass>(context);
}

Renderer parse_renderer(const std::string& text) {
  if (text == "compute") return Renderer::Compute;
  if (text == "graphics") return Renderer::Graphics;
  throw UsageError("--renderer: expected compute or graphics, got '" + text + "'");
}

// By default, room for 16 screens' worth of tiles (at least 16384 items). Past that the
// whole-particle list takes over, which is still correct, only less evenly spread.
uint32_t ComputeRasterizer::large_tile_capacity(const FrameRequest& request) const {
  if (options_.large_tile_capacity) return options_.large_tile_capacity;
  const uint64_t pixels = uint64_t{request.width} * request.height;
  return static_cast<uint32_t>(std::max<uint64_t>(16384, pixels / 256));
}

uint64_t ComputeRasterizer::max_pixels() const {
  return std::min<uint64_t>(context_.info().max_memory_allocation_size / sizeof(uint64_t),
                            UINT32_MAX);
}

void ComputeRasterizer::check_request(const FrameRequest& request) const {
  const uint64_t pixels = uint64_t{request.width} * request.height;
  VKI_REQUIRE(request.width >= 1 && request.height >= 1, UsageError,
              "--size: width and height must be at least 1");
  VKI_REQUIRE(pixels <= max_pixels(), UsageError,
              "--size " << request.width << "x" << request.height << ": the key image needs "
                        << pixels * 8 << " bytes; " << context_.info().name << " allows at most "
                        << max_pixels() << " pixels per image ("
                        << context_.info().max_memory_allocation_size << " bytes per buffer)");
  if (graphics_pass_) graphics_pass_->check_extent(request.width, request.height);
  VKI_REQUIRE(
      std::isfinite(request.splat_below_px) && request.splat_below_px >= 0, UsageError,
      "--splat-below: expected a finite number of pixels >= 0, got " << request.splat_below_px);
}

void ComputeRasterizer::upload(const Particles& particles, const FrameRequest& request,
                               Frame& frame) {
  Clock::time_point start = Clock::now();
  check_request(request);
  uint64_t n = particles.size();
  uint64_t limit = context_.info().max_memory_allocation_size / (4 * sizeof(float));
  VKI_REQUIRE(n < UINT32_MAX && n <= limit, UsageError,
              particles.source << ": " << n << " particles need " << n * 16
                               << " bytes in one buffer; " << context_.info().name
                               << " allows at most " << std::min<uint64_t>(limit, UINT32_MAX - 1)
                               << " particles (" << context_.info().max_memory_allocation_size
                               << " bytes)");
  VKI_REQUIRE(
      !particles.has_scalar() || particles.scalar.size() == n, UsageError,
      particles.source << ": " << particles.scalar.size() << " scalars for " << n << " particles");
  VKI_REQUIRE(particles.global_index.empty() || particles.global_index.size() == n, UsageError,
              particles.source << ": " << particles.global_index.size() << " global indices for "
                               << n << " particles");
  // Rebase on the eye in double precision, then narrow: float32 keeps ~7 digits of the
  // distance from the eye, not of the distance from the origin.
  prepare(request, n, frame);
  reserve(context_, spheres_, std::max<uint64_t>(n, 1) * 16, vk::MemoryIntent::DeviceLocal);
  const glm::dvec3 eye = request.camera.eye;
  spheres_.upload_generated(
      n * 16,
      [&](std::span<std::byte> chunk, VkDeviceSize offset) {
        float* out = reinterpret_cast<float*>(chunk.data());
        const Sphere* in = particles.spheres.data() + offset / 16;
        parallel_for(chunk.size() / 16, [&](uint64_t begin, uint64_t end) {
          for (uint64_t i = begin; i < end; ++i) {
            out[4 * i + 0] = static_cast<float>(in[i].x - eye.x);
            out[4 * i + 1] = static_cast<float>(in[i].y - eye.y);
            out[4 * i + 2] = static_cast<float>(in[i].z - eye.z);
            out[4 * i + 3] = static_cast<float>(in[i].radius);
          }
        });
      },
      staging_);
  const bool with_scalars = particles.has_scalar() && request.style.color_by == ColorBy::Scalar;
  if (with_scalars) {
    std::vector<float> scalars(particles.scalar.begin(), particles.scalar.end());
    reserve(context_, scalars_, std::max<uint64_t>(n, 1) * sizeof(float),
            vk::MemoryIntent::DeviceLocal);
    scalars_.upload(bytes_of(scalars));
  }
  has_ids_ = !particles.global_index.empty();
  if (has_ids_) {
    reserve(context_, ids_, n * sizeof(uint32_t), vk::MemoryIntent::DeviceLocal);
    ids_.upload(bytes_of(particles.global_index));
  }
  scalar_range_ = scalar_range(request.style, particles);
  source_ = {spheres_.address(), with_scalars ? scalars_.address() : 0, glm::vec3(0.0f)};
  frame.timings.upload_ms += ms_since(start);
}

void ComputeRasterizer::use_shared(const SharedSpheres& shared, const FrameRequest& request,
                                   Frame& frame) {
  check_request(request);
  VKI_REQUIRE(shared.spheres && shared.spheres->size() >= shared.count * 16, UsageError,
              "shared particle buffer of " << (shared.spheres ? shared.spheres->size() : 0)
                                           << " bytes cannot hold " << shared.count
                                           << " spheres (16 bytes each)");
  VKI_REQUIRE(!shared.scalars || shared.scalars->size() >= shared.count * 4, UsageError,
              "shared scalar buffer of " << shared.scalars->size() << " bytes cannot hold "
                                         << shared.count << " float32 values");
  VKI_REQUIRE(shared.count < UINT32_MAX, UsageError,
              shared.count << " shared particles: at most " << UINT32_MAX - 1 << " per frame");
  prepare(request, shared.count, frame);
  has_ids_ = false;
  scalar_range_ = shared.scalar_range;
  // The shaders subtract `origin` from every position: the eye, in the buffer's frame.
  source_ = {shared.spheres->address(), shared.scalars ? shared.scalars->address() : 0,
             glm::vec3(request.camera.eye - shared.origin)};
}

void ComputeRasterizer::prepare(const FrameRequest& request, uint64_t n, Frame& frame) {
  reserve(context_, large_list_, (n + 1) * sizeof(uint32_t), vk::MemoryIntent::DeviceLocal);
  reserve(context_, large_tiles_, 8 + large_tile_capacity(request) * 8,
          vk::MemoryIntent::DeviceLocal);
  const uint64_t pixels = uint64_t{request.width} * request.height;
  reserve(context_, keys_, pixels * sizeof(uint64_t),
          options_.exportable_keys ? vk::MemoryIntent::Exportable : vk::MemoryIntent::DeviceLocal);
  particle_count_ = n;
  frame.width = request.width;
  frame.height = request.height;
  frame.counts.input = n;
}

void ComputeRasterizer::record_raster(VkCommandBuffer cb, const FrameRequest& request) {
  VkPipelineStageFlags raster_stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  if (graphics_pass_) raster_stages = GraphicsSpherePass::kShaderStages;
  vkCmdFillBuffer(cb, keys_.handle(), 0, VK_WHOLE_SIZE, 0xffffffffu);
  vkCmdFillBuffer(cb, counters_.handle(), 0, VK_WHOLE_SIZE, 0);
  vkCmdFillBuffer(cb, large_list_.handle(), 0, sizeof(uint32_t), 0);
  vkCmdFillBuffer(cb, large_tiles_.handle(), 0, sizeof(uint32_t), 0);
  vk::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, raster_stages,
              VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  uint64_t params = params_.address();
  if (graphics_pass_) {
    graphics_pass_->record(cb, params, request.width, request.height, particle_count_);
  } else {
    vk::Grid grid = vk::grid_for((particle_count_ + kSmallGroup - 1) / kSmallGroup,
                                 context_.info().max_compute_work_group_count[0]);
    small_pass_.dispatch(cb, &params, grid.x, grid.y);
    vk::compute_to_compute_barrier(cb);
    large_pass_.dispatch(cb, &params, particle_count_ ? options_.large_groups : 0);
  }
  vk::barrier(cb, raster_stages, VK_ACCESS_SHADER_WRITE_BIT,
              VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                  VK_PIPELINE_STAGE_HOST_BIT,
              VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                  VK_ACCESS_HOST_READ_BIT);
}

void ComputeRasterizer::render_keys(const FrameRequest& request, Payload payload, Frame& frame) {
  const CameraBasis basis = camera_basis(request.camera, request.width, request.height);
  auto [scalar_lo, scalar_hi] = scalar_range_;
  glsl::RasterParams p{};
  p.spheres = source_.spheres;
  p.scalars = request.style.color_by == ColorBy::Scalar ? source_.scalars : 0;
  p.ids = has_ids_ ? ids_.address() : 0;
  p.keys = keys_.address();
  p.large_tiles = large_tiles_.address();
  p.large_list = large_list_.address();
  p.counters = counters_.address();
  p.origin = source_.origin;
  p.tan_x = static_cast<float>(basis.tan_x);
  p.tan_y = static_cast<float>(basis.tan_y);
  p.right = glm::vec3(basis.right);
  p.up = glm::vec3(basis.up);
  p.forward = glm::vec3(basis.forward);
  p.width = request.width;
  p.height = request.height;
  p.count = static_cast<uint32_t>(particle_count_);
  p.payload = static_cast<uint32_t>(payload);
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
  std::memcpy(params_.mapped(), &p, sizeof p);

  vk::Timestamps timestamps(context_, 2);
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    timestamps.reset(cb);
    timestamps.write(cb, 0);
    record_raster(cb, request);
    timestamps.write(cb, 1);
  });
  if (!frame.timings.render_ms) frame.timings.render_ms = timestamps.elapsed_ms(0, 1);
  glsl::RasterCounters slots[glsl::kCounterSlots], counters{};
  std::memcpy(slots, counters_.mapped(), sizeof slots);
  for (const glsl::RasterCounters& c : slots) {
    counters.skipped += c.skipped;
    counters.culled += c.culled;
    counters.large += c.large;
    counters.splats += c.splats;
  }
  frame.counts.skipped = counters.skipped;
  frame.counts.culled = counters.culled;
  frame.counts.large = counters.large;
  frame.counts.splats = counters.splats;
}

void ComputeRasterizer::resolve(const FrameRequest& request, Frame& frame) {
  const uint64_t pixels = uint64_t{request.width} * request.height;
  if (request.want_rgba)
    reserve(context_, rgba_, pixels * sizeof(uint32_t), vk::MemoryIntent::DeviceLocal);
  if (request.want_depth)
    reserve(context_, depth_, pixels * sizeof(float), vk::MemoryIntent::DeviceLocal);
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
  Clock::time_point start = Clock::now();
  if (request.want_rgba) {
    frame.rgba.resize(pixels);
    rgba_.read(std::as_writable_bytes(std::span(frame.rgba)));
  }
  if (request.want_depth) {
    frame.depth.resize(pixels);
    depth_.read(std::as_writable_bytes(std::span(frame.depth)));
  }
  frame.timings.readback_ms += ms_since(start);
}

void ComputeRasterizer::read_ids(Frame& frame) {
  Clock::time_point start = Clock::now();
  const uint64_t pixels = uint64_t{frame.width} * frame.height;
  std::vector<uint64_t> keys(pixels);
  keys_.read(std::as_writable_bytes(std::span(keys)));
  frame.ids.resize(pixels);
  for (uint64_t i = 0; i < pixels; ++i)
    frame.ids[i] = keys[i] == kBackgroundKey ? -1 : int64_t{key_payload(keys[i])};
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
