#include "cuda_interop/external_memory.hpp"

#include <unistd.h>

#include "cuda_interop/cuda_check.hpp"
#include "vk/buffer.hpp"

namespace vki::cuda {

CudaExternalBuffer::CudaExternalBuffer(const vk::Buffer& buffer) : size_(buffer.size()) {
  const int fd = buffer.export_fd();
  cudaExternalMemoryHandleDesc desc{};
  desc.type = cudaExternalMemoryHandleTypeOpaqueFd;
  desc.handle.fd = fd;
  desc.size = buffer.allocation_size();  // the whole allocation, as Vulkan made it
  cudaExternalMemory_t memory = nullptr;
  cudaError_t imported = cudaImportExternalMemory(&memory, &desc);
  if (imported != cudaSuccess) close(fd);  // ownership passes to CUDA only on success
  VKI_CUDA_CHECK(imported);
  memory_ = memory;

  cudaExternalMemoryBufferDesc mapping{};
  mapping.offset = 0;  // vk::Buffer binds its memory at offset 0
  mapping.size = buffer.size();
  cudaError_t mapped = cudaExternalMemoryGetMappedBuffer(&data_, memory, &mapping);
  if (mapped != cudaSuccess) {
    cudaDestroyExternalMemory(memory);
    VKI_CUDA_CHECK(mapped);
  }
}

CudaExternalBuffer::~CudaExternalBuffer() {
  // Mapped buffers must be freed before their external memory is destroyed.
  cudaFree(data_);
  cudaDestroyExternalMemory(static_cast<cudaExternalMemory_t>(memory_));
}

}  // namespace vki::cuda
