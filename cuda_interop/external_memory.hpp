// A Vulkan buffer's memory seen from CUDA. Lifetime and ownership rules:
//   - The vk::Buffer must be MemoryIntent::Exportable and must outlive this object.
//   - The constructor exports a new fd; once cudaImportExternalMemory succeeds, the CUDA driver
//     owns that fd (it must not be closed by us); if the import fails, the fd is closed here.
//   - The destructor frees the mapped pointer (cudaFree) and then the external memory object
//     (cudaDestroyExternalMemory); only after that may Vulkan free the memory. Declare the
//     CudaExternalBuffer after the vk::Buffer it imports, so it is destroyed first.
// Access from the two APIs is ordered by the caller (timeline semaphores, queue_ownership.hpp).
// This header has no CUDA types in it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vki::vk {
class Buffer;
}

namespace vki::cuda {

class CudaExternalBuffer {
 public:
  explicit CudaExternalBuffer(const vk::Buffer& buffer);
  ~CudaExternalBuffer();
  CudaExternalBuffer(const CudaExternalBuffer&) = delete;
  CudaExternalBuffer& operator=(const CudaExternalBuffer&) = delete;

  void* data() const { return data_; }     // CUDA device pointer to the buffer's first byte
  uint64_t size() const { return size_; }  // the buffer's size (not the allocation's)
  template <class T>
  T* as() const {
    return static_cast<T*>(data_);
  }

 private:
  void* memory_ = nullptr;  // cudaExternalMemory_t
  void* data_ = nullptr;
  uint64_t size_ = 0;
};

}  // namespace vki::cuda
