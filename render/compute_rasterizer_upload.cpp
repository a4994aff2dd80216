// ComputeRasterizer: the checks of a request and of the particles, and getting the particles onto
// the device: uploaded in chunks rebased on the eye, or a simulation's shared buffer read in place.
#include <algorithm>
#include <cmath>

#include "render/compute_rasterizer.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"
#include "util/parallel.hpp"

namespace vki {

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

uint64_t ComputeRasterizer::chunk_particles() const {
  const uint64_t most = std::min(context_.info().max_memory_allocation_size / (4 * sizeof(float)),
                                 kMostChunkParticles);
  return options_.chunk_particles ? std::min(options_.chunk_particles, most) : most;
}

void check_particle_memory(const vk::DeviceInfo& info, const Particles& particles,
                           bool with_scalars, uint64_t chunk_particles, uint64_t image_pixels,
                           uint64_t pass_bytes) {
  const uint64_t n = particles.size(), chunk = std::min(n, chunk_particles);
  const uint64_t per_particle =
      16 + (with_scalars ? 4 : 0) + (particles.global_index.empty() ? 0 : 4);
  // + a chunk's large list, screen-bin order and bins; the keys, RGBA8 and depth of the image
  const uint64_t bytes =
      n * per_particle + 3 * chunk * sizeof(uint32_t) + image_pixels * 16 + pass_bytes;
  VKI_REQUIRE(bytes <= info.device_local_heap_bytes, UsageError,
              particles.source << ": " << n << " particles need " << bytes
                               << " bytes of device memory (" << per_particle
                               << " per particle, plus work buffers and the image); " << info.name
                               << " has " << info.device_local_heap_bytes
                               << " bytes in its largest device-local heap");
}

void ComputeRasterizer::upload(const Particles& particles, const FrameRequest& request,
                               Frame& frame) {
  Clock::time_point start = Clock::now();
  check_request(request);
  const uint64_t n = particles.size();
  // IDs are 32-bit key payloads, and UINT32_MAX marks the background.
  VKI_REQUIRE(n < UINT32_MAX, UsageError,
              particles.source << ": " << n << " particles; at most " << UINT32_MAX - 1
                               << " per rank (particle IDs are 32-bit)");
  VKI_REQUIRE(
      !particles.has_scalar() || particles.scalar.size() == n, UsageError,
      particles.source << ": " << particles.scalar.size() << " scalars for " << n << " particles");
  VKI_REQUIRE(particles.global_index.empty() || particles.global_index.size() == n, UsageError,
              particles.source << ": " << particles.global_index.size() << " global indices for "
                               << n << " particles");
  const bool with_scalars = particles.has_scalar() && request.style.color_by == ColorBy::Scalar;
  const uint64_t per_chunk = chunk_particles(), largest_chunk = std::min(n, per_chunk);
  check_particle_memory(context_.info(), particles, with_scalars, per_chunk,
                        uint64_t{request.width} * request.height,
                        occlusion_bytes(request, largest_chunk));
  prepare(request, n, largest_chunk, frame);
  const uint64_t chunks = std::max<uint64_t>(1, (n + per_chunk - 1) / per_chunk);
  uploaded_.resize(chunks);  // frees the buffers of chunks a bigger upload needed
  chunks_.clear();
  const glm::dvec3 eye = request.camera.eye;
  for (uint64_t c = 0; c < chunks; ++c) {
    const uint64_t first = c * per_chunk, count = std::min(per_chunk, n - first);
    ChunkBuffers& b = uploaded_[c];
    vk::reserve(context_, b.spheres, std::max<uint64_t>(count, 1) * 16,
                vk::MemoryIntent::DeviceLocal);
    // Rebase on the eye in double precision, then narrow: float32 keeps ~7 digits of the
    // distance from the eye, not of the distance from the origin.
    b.spheres.upload_generated(
        count * 16,
        [&](std::span<std::byte> bytes, VkDeviceSize offset) {
          float* out = reinterpret_cast<float*>(bytes.data());
          const Sphere* in = particles.spheres.data() + first + offset / 16;
          parallel_for(bytes.size() / 16, [&](uint64_t begin, uint64_t end) {
            for (uint64_t i = begin; i < end; ++i) {
              out[4 * i + 0] = static_cast<float>(in[i].x - eye.x);
              out[4 * i + 1] = static_cast<float>(in[i].y - eye.y);
              out[4 * i + 2] = static_cast<float>(in[i].z - eye.z);
              out[4 * i + 3] = static_cast<float>(in[i].radius);
            }
          });
        },
        staging_);
    Chunk chunk{b.spheres.address(), 0, 0, first, count};
    if (!with_scalars) b.scalars = {};
    if (particles.global_index.empty()) b.ids = {};
    if (with_scalars) {
      vk::reserve(context_, b.scalars, std::max<uint64_t>(count, 1) * sizeof(float),
                  vk::MemoryIntent::DeviceLocal);
      // Narrowed straight into the staging memory, like the spheres: no host copy of the chunk.
      b.scalars.upload_generated(
          count * sizeof(float),
          [&](std::span<std::byte> bytes, VkDeviceSize offset) {
            float* out = reinterpret_cast<float*>(bytes.data());
            const double* in = particles.scalar.data() + first + offset / sizeof(float);
            parallel_for(bytes.size() / sizeof(float), [&](uint64_t begin, uint64_t end) {
              for (uint64_t i = begin; i < end; ++i) out[i] = static_cast<float>(in[i]);
            });
          },
          staging_);
      chunk.scalars = b.scalars.address();
    }
    if (!particles.global_index.empty()) {
      vk::reserve(context_, b.ids, std::max<uint64_t>(count, 1) * sizeof(uint32_t),
                  vk::MemoryIntent::DeviceLocal);
      b.ids.upload(std::as_bytes(std::span(particles.global_index).subspan(first, count)),
                   staging_);
      chunk.ids = b.ids.address();
    }
    chunks_.push_back(chunk);
  }
  scalar_range_ = scalar_range(request.style, particles);
  origin_ = glm::vec3(0.0f);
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
  // Read in place, in pieces of at most chunk_particles() (kMostChunkParticles in one buffer).
  const uint64_t per_chunk = chunk_particles();
  prepare(request, shared.count, std::min(shared.count, per_chunk), frame);
  scalar_range_ = shared.scalar_range;
  chunks_.clear();
  for (uint64_t first = 0; first == 0 || first < shared.count; first += per_chunk) {
    const uint64_t scalars = shared.scalars ? shared.scalars->address() + first * sizeof(float) : 0;
    chunks_.push_back({shared.spheres->address() + first * 4 * sizeof(float), scalars, 0, first,
                       std::min(per_chunk, shared.count - first)});
  }
  // The shaders subtract `origin` from every position: the eye, in the buffer's frame.
  origin_ = glm::vec3(request.camera.eye - shared.origin);
}

void ComputeRasterizer::prepare(const FrameRequest& request, uint64_t n, uint64_t largest_chunk,
                                Frame& frame) {
  vk::reserve(context_, large_list_, (largest_chunk + 1) * sizeof(uint32_t),
              vk::MemoryIntent::DeviceLocal);
  vk::reserve(context_, large_tiles_, 8 + large_tile_capacity(request) * 8,
              vk::MemoryIntent::DeviceLocal);
  const uint64_t pixels = uint64_t{request.width} * request.height;
  vk::reserve(
      context_, keys_, pixels * sizeof(uint64_t),
      options_.exportable_keys ? vk::MemoryIntent::Exportable : vk::MemoryIntent::DeviceLocal);
  particle_count_ = n;
  largest_chunk_ = largest_chunk;
  frame.width = request.width;
  frame.height = request.height;
  frame.counts.input = n;
}

}  // namespace vki
