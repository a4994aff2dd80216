#include "composite/composite_buffers.hpp"

namespace vki::composite {

std::span<uint64_t> CompositeBuffers::take_keys(size_t count) {
  if (taken_ == buffers_.size()) buffers_.emplace_back();
  Buffer& buffer = buffers_[taken_++];
  if (buffer.capacity < count) {
    buffer.keys.reset();  // release before allocating: never hold both
    buffer.keys = std::make_unique_for_overwrite<uint64_t[]>(count);
    buffer.capacity = count;
  }
  return {buffer.keys.get(), count};
}

std::span<std::byte> CompositeBuffers::take_bytes(size_t bytes) {
  return std::as_writable_bytes(take_keys((bytes + 7) / 8)).first(bytes);
}

size_t CompositeBuffers::bytes_held() const {
  size_t total = 0;
  for (const Buffer& buffer : buffers_) total += buffer.capacity * sizeof(uint64_t);
  return total;
}

}  // namespace vki::composite
