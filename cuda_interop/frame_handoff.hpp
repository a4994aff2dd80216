// The two timelines that order a simulation's CUDA writes and the render's Vulkan reads of the
// shared particle buffers, in both directions:
//   written  — the simulation's stream signals n when step n is in the shared buffers;
//   released — the render signals n when it no longer reads step n.
// Steps count from 1; `released` starts at 0, so step 1 may be written at once. The simulation
// writes step n after begin_write(stream, n), which waits for released >= n - 1: at most one
// step is in flight, and a frame can never see a half-written step. Both semaphores are Vulkan
// timelines exported to CUDA; Vulkan's side waits and signals from the host (vk::Context submits
// block), so the render's own work is ordered by submit_and_wait.
#pragma once

#include <cstdint>

#include "cuda_interop/external_timeline.hpp"
#include "vk/timeline.hpp"

namespace vki::vk {
class Context;
}

namespace vki::cuda {

class FrameHandoff {
 public:
  explicit FrameHandoff(vk::Context& context);

  // Simulation side, enqueued on its stream.
  void begin_write(Stream stream, uint64_t step);
  void end_write(Stream stream, uint64_t step);

  // Render side. wait_written returns false if `timeout_ns` passed before step `step` was written.
  bool wait_written(uint64_t step, uint64_t timeout_ns) const;
  void release(uint64_t step);

 private:
  // Vulkan semaphores first: their CUDA imports are destroyed before them.
  vk::TimelineSemaphore written_, released_;
  CudaTimeline cuda_written_, cuda_released_;
};

}  // namespace vki::cuda
