// The device messages of CudaKeyImage (composite::MessageStore), for the GPU transports: exact
// messages are made and combined in device memory (a device copy out, the min kernel in), so in
// GGG keys never visit the host. Sparse and compact messages are encoded and decoded on the host
// for now (a device encoder for sparse needs a stream compaction; compact needs the agreed depth
// range, which PixelCodec keeps private), staged through the same device buffers, so every codec
// works over every GPU transport and gives the same bits as the host path.
#pragma once

#include <memory>
#include <vector>

#include "cuda_interop/cuda_key_image.hpp"

namespace vki::cuda {

class CudaDeviceMessages : public composite::MessageStore {
 public:
  explicit CudaDeviceMessages(CudaKeyImage& image);
  ~CudaDeviceMessages() override;
  CudaDeviceMessages(const CudaDeviceMessages&) = delete;
  CudaDeviceMessages& operator=(const CudaDeviceMessages&) = delete;

  std::span<std::byte> receive_buffer(size_t bytes) override;
  std::span<const std::byte> encode(composite::Region region, const composite::PixelCodec& codec,
                                    bool skip_background) override;
  void receive(composite::Region region, std::span<const std::byte> message,
               const composite::PixelCodec& codec, composite::ReceiveMode mode) override;
  void end_round() override { next_ = 0; }

 private:
  struct Allocation {
    std::byte* data = nullptr;
    size_t bytes = 0;
  };
  // The next buffer of the round: reused from earlier rounds when large enough.
  std::byte* buffer(size_t bytes);
  bool all_background(composite::Region region);

  CudaKeyImage& image_;
  Stream stream_ = nullptr;
  uint32_t* covered_ = nullptr;  // device flag of all_background
  std::vector<Allocation> pool_;
  size_t next_ = 0;
  std::vector<uint64_t> host_keys_;
  std::vector<std::byte> host_bytes_;
};

}  // namespace vki::cuda
