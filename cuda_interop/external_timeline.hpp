// A Vulkan timeline semaphore (created exportable) imported into CUDA, so a CUDA stream can
// signal "step n written" and wait for "frame n done reading" without the host in between.
// The semaphore's fd passes to the CUDA driver on a successful import (closed here otherwise);
// the vk::TimelineSemaphore must outlive this object. No CUDA types in this header: a stream is
// passed as cudaStream_t, which CUDA itself declares as a pointer to the opaque CUstream_st.
#pragma once

#include <cstdint>

struct CUstream_st;

namespace vki::vk {
class TimelineSemaphore;
}

namespace vki::cuda {

using Stream = CUstream_st*;  // == cudaStream_t

class CudaTimeline {
 public:
  explicit CudaTimeline(const vk::TimelineSemaphore& semaphore);
  ~CudaTimeline();
  CudaTimeline(const CudaTimeline&) = delete;
  CudaTimeline& operator=(const CudaTimeline&) = delete;

  // Enqueued on `stream`: set the counter to `value` once the stream's earlier work is done.
  void signal(Stream stream, uint64_t value);
  // Enqueued on `stream`: later work on the stream starts only once the counter reaches `value`.
  void wait(Stream stream, uint64_t value);

 private:
  void* semaphore_ = nullptr;  // cudaExternalSemaphore_t
};

}  // namespace vki::cuda
