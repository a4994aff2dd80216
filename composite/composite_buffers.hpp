// Host memory the executor keeps from one composite to the next: the rounds' message buffers and
// the keys of the regions they send. A rank compositing frame after frame passes the same one,
// so a large image's messages (64 MiB a region at 4096², above glibc's 32 MiB mmap threshold) are
// not mapped, zero-filled and faulted in again every frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace vki::composite {

class CompositeBuffers {
 public:
  // Room for `count` keys, uninitialized, valid until recycle(). Buffers are handed out in order
  // and each grows to the largest size asked of it: the same schedule asks the same sizes in the
  // same order every frame, so from the second frame on nothing is allocated.
  std::span<uint64_t> take_keys(size_t count);
  // The same as bytes (8-byte aligned).
  std::span<std::byte> take_bytes(size_t bytes);
  // Every buffer taken may be handed out again: the round that used them is over.
  void recycle() { taken_ = 0; }
  // Host memory held (the tests check that a repeated frame adds none).
  size_t bytes_held() const;

 private:
  struct Buffer {
    std::unique_ptr<uint64_t[]> keys;
    size_t capacity = 0;  // in keys
  };
  std::vector<Buffer> buffers_;  // moving the unique_ptrs leaves taken spans valid
  size_t taken_ = 0;
};

}  // namespace vki::composite
