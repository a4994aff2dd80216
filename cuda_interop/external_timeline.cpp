#include "cuda_interop/external_timeline.hpp"

#include <unistd.h>

#include "cuda_interop/cuda_check.hpp"
#include "vk/timeline.hpp"

namespace vki::cuda {
namespace {

cudaExternalSemaphore_t handle(void* semaphore) {
  return static_cast<cudaExternalSemaphore_t>(semaphore);
}

}  // namespace

CudaTimeline::CudaTimeline(const vk::TimelineSemaphore& semaphore) {
  const int fd = semaphore.export_fd();
  cudaExternalSemaphoreHandleDesc desc{};
  desc.type = cudaExternalSemaphoreHandleTypeTimelineSemaphoreFd;
  desc.handle.fd = fd;
  cudaExternalSemaphore_t imported = nullptr;
  cudaError_t result = cudaImportExternalSemaphore(&imported, &desc);
  if (result != cudaSuccess) close(fd);  // ownership passes to CUDA only on success
  VKI_CUDA_CHECK(result);
  semaphore_ = imported;
}

CudaTimeline::~CudaTimeline() { cudaDestroyExternalSemaphore(handle(semaphore_)); }

void CudaTimeline::signal(Stream stream, uint64_t value) {
  cudaExternalSemaphore_t semaphore = handle(semaphore_);
  cudaExternalSemaphoreSignalParams params{};
  params.params.fence.value = value;
  VKI_CUDA_CHECK(cudaSignalExternalSemaphoresAsync(&semaphore, &params, 1, stream));
}

void CudaTimeline::wait(Stream stream, uint64_t value) {
  cudaExternalSemaphore_t semaphore = handle(semaphore_);
  cudaExternalSemaphoreWaitParams params{};
  params.params.fence.value = value;
  VKI_CUDA_CHECK(cudaWaitExternalSemaphoresAsync(&semaphore, &params, 1, stream));
}

}  // namespace vki::cuda
