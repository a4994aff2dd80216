#include "cuda_interop/shared_particles.hpp"

#include <cstring>
#include <vector>

#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/queue_ownership.hpp"
#include "vk/context.hpp"

namespace vki::cuda {

// Events around the last copy_in; cudaEventElapsedTime needs both recorded.
struct SharedParticles::CopyTimer {
  cudaEvent_t start = nullptr, stop = nullptr;
  bool recorded = false;
  CopyTimer() {
    VKI_CUDA_CHECK(cudaEventCreate(&start));
    VKI_CUDA_CHECK(cudaEventCreate(&stop));
  }
  ~CopyTimer() {
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
  }
};

SharedParticles::SharedParticles(vk::Context& context, const SharedParticlesLayout& layout)
    : context_(context), layout_(layout) {
  VKI_REQUIRE(layout.capacity > 0, UsageError, "shared particles: capacity must be positive");
  positions_ =
      vk::Buffer(context, layout.capacity * 4 * value_bytes(), vk::MemoryIntent::Exportable);
  positions_cuda_ = std::make_unique<CudaExternalBuffer>(positions_);
  if (layout.scalar) {
    scalars_ = vk::Buffer(context, layout.capacity * value_bytes(), vk::MemoryIntent::Exportable);
    scalars_cuda_ = std::make_unique<CudaExternalBuffer>(scalars_);
  }
  timer_ = std::make_unique<CopyTimer>();
}

SharedParticles::~SharedParticles() = default;

void SharedParticles::require_element_bytes(uint64_t bytes, uint64_t values) const {
  VKI_REQUIRE(bytes == values * value_bytes(), UsageError,
              "shared particles: an element of " << bytes << " bytes does not match the layout's "
                                                 << values << " values of " << value_bytes()
                                                 << " bytes");
}

void SharedParticles::acquire(VkCommandBuffer cb) const {
  acquire_from_external(cb, positions_, context_.queue_family());
  if (layout_.scalar) acquire_from_external(cb, scalars_, context_.queue_family());
}

void SharedParticles::release(VkCommandBuffer cb) const {
  release_to_external(cb, positions_, context_.queue_family());
  if (layout_.scalar) release_to_external(cb, scalars_, context_.queue_family());
}

void SharedParticles::copy_in(Stream stream, const void* positions, const void* scalars,
                              uint64_t count) {
  VKI_REQUIRE(count <= layout_.capacity, UsageError,
              "shared particles: copy of " << count << " particles exceeds the capacity of "
                                           << layout_.capacity);
  VKI_REQUIRE((scalars != nullptr) == layout_.scalar, UsageError,
              "shared particles: copy_in " << (scalars ? "has" : "lacks")
                                           << " a scalar array, the layout "
                                           << (layout_.scalar ? "has one" : "has none"));
  VKI_CUDA_CHECK(cudaEventRecord(timer_->start, stream));
  VKI_CUDA_CHECK(cudaMemcpyAsync(this->positions(), positions, count * 4 * value_bytes(),
                                 cudaMemcpyDeviceToDevice, stream));
  if (scalars)
    VKI_CUDA_CHECK(cudaMemcpyAsync(this->scalars(), scalars, count * value_bytes(),
                                   cudaMemcpyDeviceToDevice, stream));
  VKI_CUDA_CHECK(cudaEventRecord(timer_->stop, stream));
  timer_->recorded = true;
}

double SharedParticles::last_copy_ms() const {
  if (!timer_->recorded) return 0;
  VKI_CUDA_CHECK(cudaEventSynchronize(timer_->stop));
  float ms = 0;
  VKI_CUDA_CHECK(cudaEventElapsedTime(&ms, timer_->start, timer_->stop));
  return ms;
}

namespace {

template <class T>
void widen(const std::vector<std::byte>& raw, uint64_t count, Particles& out) {
  std::vector<T> values(count * 4);
  std::memcpy(values.data(), raw.data(), values.size() * sizeof(T));
  out.spheres.resize(count);
  for (uint64_t i = 0; i < count; ++i)
    out.spheres[i] = {values[4 * i], values[4 * i + 1], values[4 * i + 2], values[4 * i + 3]};
}

template <class T>
std::vector<double> widen_scalars(const std::vector<std::byte>& raw, uint64_t count) {
  std::vector<T> values(count);
  std::memcpy(values.data(), raw.data(), values.size() * sizeof(T));
  return std::vector<double>(values.begin(), values.end());
}

}  // namespace

Particles SharedParticles::read_particles(uint64_t count) const {
  VKI_REQUIRE(
      count <= layout_.capacity, UsageError,
      "shared particles: " << count << " particles exceed the capacity of " << layout_.capacity);
  Particles out;
  if (count == 0) return out;
  const uint64_t position_bytes = count * 4 * value_bytes(), scalar_bytes = count * value_bytes();
  vk::Buffer staging(context_, position_bytes + (layout_.scalar ? scalar_bytes : 0),
                     vk::MemoryIntent::Readback);
  context_.submit_and_wait([&](VkCommandBuffer cb) {
    acquire(cb);
    VkBufferCopy copy{0, 0, position_bytes};
    vkCmdCopyBuffer(cb, positions_.handle(), staging.handle(), 1, &copy);
    if (layout_.scalar) {
      VkBufferCopy scalar_copy{0, position_bytes, scalar_bytes};
      vkCmdCopyBuffer(cb, scalars_.handle(), staging.handle(), 1, &scalar_copy);
    }
    release(cb);
    vk::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  });
  std::vector<std::byte> raw(staging.size());
  staging.read(raw);
  std::vector<std::byte> scalar_raw(raw.begin() + static_cast<ptrdiff_t>(position_bytes),
                                    raw.end());
  if (layout_.precision == Precision::Float32) {
    widen<float>(raw, count, out);
    out.input_was_float32 = true;
    if (layout_.scalar) out.scalar = widen_scalars<float>(scalar_raw, count);
  } else {
    widen<double>(raw, count, out);
    if (layout_.scalar) out.scalar = widen_scalars<double>(scalar_raw, count);
  }
  out.source = "shared particle buffers";
  return out;
}

}  // namespace vki::cuda
