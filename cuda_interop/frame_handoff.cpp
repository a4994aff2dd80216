#include "cuda_interop/frame_handoff.hpp"

#include "util/error.hpp"

namespace vki::cuda {

FrameHandoff::FrameHandoff(vk::Context& context)
    : written_(context, 0, true),
      released_(context, 0, true),
      cuda_written_(written_),
      cuda_released_(released_) {}

void FrameHandoff::begin_write(Stream stream, uint64_t step) {
  VKI_REQUIRE(step >= 1, UsageError, "frame handoff: steps count from 1, got " << step);
  cuda_released_.wait(stream, step - 1);
}

void FrameHandoff::end_write(Stream stream, uint64_t step) { cuda_written_.signal(stream, step); }

bool FrameHandoff::wait_written(uint64_t step, uint64_t timeout_ns) const {
  return written_.wait(step, timeout_ns);
}

void FrameHandoff::release(uint64_t step) { released_.signal(step); }

}  // namespace vki::cuda
