// A key image in memory both APIs address: an exportable Vulkan buffer of width*height keys
// imported into CUDA, so the CUDA combine kernels and GPU transports work on it in place. Until
// the rasterizer renders into it directly, copy_from() brings a rendered key buffer in with one
// device copy (and releases the buffer to CUDA), copy_to() takes the composite back for decode.
// CUDA work on keys() must be finished (its stream synchronized) before copy_to().
#pragma once

#include <cstdint>

#include "cuda_interop/external_memory.hpp"
#include "vk/buffer.hpp"

namespace vki::vk {
class Context;
}

namespace vki::cuda {

class SharedKeyBuffer {
 public:
  SharedKeyBuffer(vk::Context& context, uint32_t width, uint32_t height);
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  uint64_t* keys() const { return cuda_.as<uint64_t>(); }  // CUDA device pointer
  const vk::Buffer& buffer() const { return buffer_; }

  void copy_from(const vk::Buffer& rendered);
  void copy_to(vk::Buffer& rendered);

 private:
  vk::Context& context_;
  uint32_t width_, height_;
  vk::Buffer buffer_;
  CudaExternalBuffer cuda_;  // after buffer_: destroyed first
};

}  // namespace vki::cuda
