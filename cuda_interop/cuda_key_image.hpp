// The CUDA combine backend: a key image that stays in CUDA device memory (typically the imported
// key buffer of a SharedKeyBuffer) while it is composited. Sends copy only their region to the
// host; received messages are copied to the device once and decoded and min-combined there by
// the kernels of combine_kernels.hpp, bit-identical to CpuKeyImage for every codec.
// Compact messages are decoded on the host for now: the device kernels need the agreed depth
// range, which PixelCodec does not expose yet (see the interop notes in docs).
#pragma once

#include <cstdint>
#include <vector>

#include "composite/key_image.hpp"
#include "cuda_interop/external_timeline.hpp"

namespace vki::cuda {

class CudaKeyImage : public composite::KeyImage {
 public:
  // `keys`: a device pointer to width*height keys that outlives this object.
  CudaKeyImage(uint64_t* keys, uint32_t width, uint32_t height);
  ~CudaKeyImage() override;
  CudaKeyImage(const CudaKeyImage&) = delete;
  CudaKeyImage& operator=(const CudaKeyImage&) = delete;

  uint32_t width() const override { return width_; }
  uint32_t height() const override { return height_; }
  const char* backend() const override { return "cuda"; }
  void read(composite::Region region, std::span<uint64_t> out) override;
  void receive(composite::Region region, std::span<const std::byte> message,
               const composite::PixelCodec& codec, composite::ReceiveMode mode) override;
  void quantize(const composite::PixelCodec& codec) override;
  composite::DepthRange depth_range() override;
  std::unique_ptr<composite::MessageStore> device_messages() override;  // device_messages.cpp

  uint64_t* keys(composite::Region region) const;  // device pointer to the region's first key

 private:
  void receive_sparse(uint64_t* dst, uint64_t pixels, std::span<const std::byte> message,
                      composite::ReceiveMode mode);
  void* device_scratch(size_t bytes);  // grown on demand, reused across receives

  uint64_t* keys_;
  uint32_t width_, height_;
  Stream stream_ = nullptr;
  void* scratch_ = nullptr;
  size_t scratch_bytes_ = 0;
  uint32_t* range_ = nullptr;  // device: depth_range's two codes
  std::vector<uint64_t> host_keys_;
};

}  // namespace vki::cuda
