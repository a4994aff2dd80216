#include "insitu/cuda_particles.hpp"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <vector>

#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/cuda_devices.hpp"
#include "cuda_interop/shared_particles.hpp"
#include "insitu/api_error.hpp"
#include "insitu/cuda_particle_kernels.hpp"
#include "insitu/particle_input.hpp"
#include "vk/context.hpp"
#include "vk/device_info.hpp"

namespace vki::insitu {
namespace {

void unsupported(const std::string& message) { throw ApiError(VKI_ERROR_UNSUPPORTED, message); }

// The Vulkan buffers are imported into the current CUDA device: it must be the same GPU.
void require_same_device(const vk::Context& context) {
  const cuda::CudaDevices found = cuda::cuda_devices();
  if (found.devices.empty())
    unsupported(
        "VKI_MEMORY_CUDA: no CUDA device (" +
        (found.unavailable_reason.empty() ? std::string("none found") : found.unavailable_reason) +
        "); use VKI_MEMORY_HOST");
  int current = 0;
  VKI_CUDA_CHECK(cudaGetDevice(&current));
  const auto device = std::find_if(found.devices.begin(), found.devices.end(),
                                   [&](const cuda::CudaDevice& d) { return d.index == current; });
  if (device != found.devices.end() && device->uuid == context.info().uuid) return;
  const std::string cuda_uuid =
      device == found.devices.end() ? "unknown" : vk::uuid_string(device->uuid);
  unsupported("VKI_MEMORY_CUDA: the Vulkan device " + context.info().name + " (uuid " +
              vk::uuid_string(context.info().uuid) + ") is not the current CUDA device " +
              std::to_string(current) + " (uuid " + cuda_uuid +
              "); set 'device' to \"uuid:" + cuda_uuid + "\"");
}

kernels::Component component(const vki_array& a, size_t offset, size_t elements) {
  const bool is_double = raw_enum(a.type) == VKI_FLOAT64;
  const size_t size = is_double ? sizeof(double) : sizeof(float);
  return {static_cast<const std::byte*>(a.data) + offset * size, is_double,
          a.stride ? a.stride : elements * size};
}

// A pointer the kernel would fault on poisons the whole CUDA context: refuse it here instead.
void require_device_pointer(const char* name, const kernels::Component& c, uint64_t count) {
  if (!c.data || count == 0) return;
  const size_t size = c.is_double ? sizeof(double) : sizeof(float);
  if (reinterpret_cast<uintptr_t>(c.data) % size != 0 || c.stride % size != 0)
    throw ApiError(VKI_ERROR_INVALID_ARGUMENT,
                   std::string("particles.") + name + ": CUDA arrays must be aligned to their " +
                       std::to_string(size) + "-byte elements (pointer and stride)");
  const void* ends[] = {c.data, static_cast<const std::byte*>(c.data) + (count - 1) * c.stride};
  for (const void* p : ends) {
    cudaPointerAttributes attributes{};
    const cudaError_t result = cudaPointerGetAttributes(&attributes, p);
    if (result == cudaSuccess &&
        (attributes.type == cudaMemoryTypeDevice || attributes.type == cudaMemoryTypeManaged))
      continue;
    cudaGetLastError();  // a failed query's error is not sticky: clear it
    throw ApiError(VKI_ERROR_INVALID_ARGUMENT,
                   std::string("particles.") + name +
                       ": memory is VKI_MEMORY_CUDA but the array is not CUDA device memory "
                       "(from its first to its last element)");
  }
}

kernels::GatherSource gather_source(const vki_particle_arrays& p) {
  kernels::GatherSource s;
  s.count = p.count;
  const bool aos = p.xyz.data != nullptr;
  s.x = aos ? component(p.xyz, 0, 3) : component(p.x, 0, 1);
  s.y = aos ? component(p.xyz, 1, 3) : component(p.y, 0, 1);
  s.z = aos ? component(p.xyz, 2, 3) : component(p.z, 0, 1);
  if (p.radius.data) s.radius = component(p.radius, 0, 1);
  s.constant_radius = p.constant_radius;
  if (p.scalar.data) s.scalar = component(p.scalar, 0, 1);
  const std::pair<const char*, const kernels::Component*> named[] = {{aos ? "xyz" : "x", &s.x},
                                                                     {"y", &s.y},
                                                                     {"z", &s.z},
                                                                     {"radius", &s.radius},
                                                                     {"scalar", &s.scalar}};
  for (const auto& [name, c] : named) require_device_pointer(name, *c, p.count);
  return s;
}

}  // namespace

CudaParticles::CudaParticles(vk::Context& context, uint64_t capacity, bool scalar)
    : context_(context) {
  require_same_device(context);
  shared_ = std::make_unique<cuda::SharedParticles>(
      context, cuda::SharedParticlesLayout{capacity, cuda::Precision::Float32, scalar});
  VKI_CUDA_CHECK(cudaMalloc(&partial_, kernels::kSummaryBlocks * sizeof(kernels::Summary)));
}

CudaParticles::~CudaParticles() { cudaFree(partial_); }

uint64_t CudaParticles::capacity() const { return shared_->layout().capacity; }
bool CudaParticles::has_scalar() const { return shared_->layout().scalar; }

vki_particle_buffers CudaParticles::pointers() const {
  float* xyzr = static_cast<float*>(shared_->positions());
  return {xyzr, xyzr + 1, xyzr + 2, xyzr + 3, shared_->scalars(), 4 * sizeof(float)};
}

void check_cuda_arrays(const vki_particle_arrays& checked) { gather_source(checked); }

void CudaParticles::wait_for_writes() const { VKI_CUDA_CHECK(cudaDeviceSynchronize()); }

composite::LocalSummary CudaParticles::prepare(const std::optional<vki_particle_arrays>& copy_in,
                                               uint64_t count) {
  VKI_REQUIRE(count <= capacity(), Error,
              count << " particles exceed the shared buffers' " << capacity());
  float* scalars = static_cast<float*>(shared_->scalars());
  auto* partial_blocks = static_cast<kernels::Summary*>(partial_);
  if (copy_in) {
    kernels::gather(gather_source(*copy_in), shared_->positions(), scalars, nullptr);
    VKI_CUDA_CHECK(cudaGetLastError());
  }
  kernels::summarize(shared_->positions(), scalars, count, partial_blocks, nullptr);
  VKI_CUDA_CHECK(cudaGetLastError());
  std::vector<kernels::Summary> partial(kernels::kSummaryBlocks);
  VKI_CUDA_CHECK(cudaMemcpy(partial.data(), partial_blocks,
                            partial.size() * sizeof(kernels::Summary), cudaMemcpyDeviceToHost));
  composite::LocalSummary mine;
  mine.count = count;
  mine.has_scalar = has_scalar() && count > 0;
  uint64_t valid = 0;
  double largest = 0, radius_sum = 0;
  for (const kernels::Summary& block : partial) {
    mine.scalar = {std::min(mine.scalar.first, block.scalar_lo),
                   std::max(mine.scalar.second, block.scalar_hi)};
    if (block.valid == 0) continue;
    valid += block.valid;
    largest = std::max(largest, block.largest);
    radius_sum += block.radius_sum;
    const glm::dvec3 lo(block.lo[0], block.lo[1], block.lo[2]);
    const glm::dvec3 hi(block.hi[0], block.hi[1], block.hi[2]);
    mine.bounds.lo = mine.bounds.empty ? lo : glm::min(mine.bounds.lo, lo);
    mine.bounds.hi = mine.bounds.empty ? hi : glm::max(mine.bounds.hi, hi);
    mine.bounds.empty = false;
  }
  // As scalar_range() does for host particles whose scalars are all non-finite.
  if (mine.has_scalar && !(mine.scalar.first <= mine.scalar.second)) mine.scalar = {0.0, 1.0};
  if (!mine.has_scalar) mine.scalar = {INFINITY, -INFINITY};
  // The shared buffers are float32 at absolute positions, whatever type the arrays had.
  if (valid > 0) mine.float32 = float32_precision(largest, radius_sum / double(valid));
  return mine;
}

void CudaParticles::render(uint64_t count, std::pair<double, double> scalar_range,
                           const std::function<void(const SharedSpheres&)>& render) const {
  context_.submit_and_wait([&](VkCommandBuffer cb) { shared_->acquire(cb); });
  const SharedSpheres spheres{&shared_->positions_buffer(), shared_->scalars_buffer(), count,
                              glm::dvec3(0.0), scalar_range};
  try {
    render(spheres);
  } catch (...) {
    context_.submit_and_wait([&](VkCommandBuffer cb) { shared_->release(cb); });
    throw;
  }
  context_.submit_and_wait([&](VkCommandBuffer cb) { shared_->release(cb); });
}

Particles CudaParticles::read(uint64_t count) const { return shared_->read_particles(count); }

}  // namespace vki::insitu
