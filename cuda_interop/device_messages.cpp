#include "cuda_interop/device_messages.hpp"

#include <algorithm>

#include "cuda_interop/combine_kernels.hpp"
#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/message_kernels.hpp"

namespace vki::cuda {

using composite::Codec;
using composite::ReceiveMode;
using composite::Region;

std::unique_ptr<composite::MessageStore> CudaKeyImage::device_messages() {
  return std::make_unique<CudaDeviceMessages>(*this);
}

CudaDeviceMessages::CudaDeviceMessages(CudaKeyImage& image) : image_(image) {
  cudaStream_t stream = nullptr;
  VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
  stream_ = stream;
  VKI_CUDA_CHECK(cudaMalloc(&covered_, sizeof(uint32_t)));
}

CudaDeviceMessages::~CudaDeviceMessages() {
  cudaStreamSynchronize(stream_);
  for (Allocation& a : pool_) cudaFree(a.data);
  cudaFree(covered_);
  cudaStreamDestroy(stream_);
}

std::byte* CudaDeviceMessages::buffer(size_t bytes) {
  bytes = std::max<size_t>(bytes, 8);  // cudaMalloc(0) gives no allocation to export
  if (next_ == pool_.size()) pool_.emplace_back();
  Allocation& a = pool_[next_++];
  if (a.bytes < bytes) {
    VKI_CUDA_CHECK(cudaFree(a.data));
    a = {};
    VKI_CUDA_CHECK(cudaMalloc(&a.data, bytes));
    a.bytes = bytes;
  }
  return a.data;
}

std::span<std::byte> CudaDeviceMessages::receive_buffer(size_t bytes) {
  return {buffer(bytes), bytes};
}

bool CudaDeviceMessages::all_background(Region region) {
  uint32_t covered = 0;
  VKI_CUDA_CHECK(cudaMemsetAsync(covered_, 0, sizeof covered, stream_));
  kernels::any_covered(image_.keys(region), image_.pixels(region), covered_, stream_);
  VKI_CUDA_CHECK(
      cudaMemcpyAsync(&covered, covered_, sizeof covered, cudaMemcpyDeviceToHost, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
  return covered == 0;
}

std::span<const std::byte> CudaDeviceMessages::encode(Region region,
                                                      const composite::PixelCodec& codec,
                                                      bool skip_background) {
  if (skip_background && all_background(region)) return {};
  const uint64_t pixels = image_.pixels(region);
  if (codec.codec() == Codec::Exact) {
    // A copy, not the region itself: the sender's own combines of this round may overwrite the
    // region while a peer is still reading the message.
    std::byte* out = buffer(pixels * 8);
    VKI_CUDA_CHECK(
        cudaMemcpyAsync(out, image_.keys(region), pixels * 8, cudaMemcpyDeviceToDevice, stream_));
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
    return {out, pixels * 8};
  }
  host_keys_.resize(pixels);
  image_.read(region, host_keys_);
  host_bytes_.clear();
  codec.encode(host_keys_, host_bytes_);
  std::byte* out = buffer(host_bytes_.size());
  VKI_CUDA_CHECK(cudaMemcpyAsync(out, host_bytes_.data(), host_bytes_.size(),
                                 cudaMemcpyHostToDevice, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
  return {out, host_bytes_.size()};
}

void CudaDeviceMessages::receive(Region region, std::span<const std::byte> message,
                                 const composite::PixelCodec& codec, ReceiveMode mode) {
  const uint64_t pixels = image_.pixels(region);
  if (codec.codec() == Codec::Exact) {
    VKI_REQUIRE(message.size() == pixels * 8, Error,
                "exact codec: " << message.size() << " bytes, expected " << pixels * 8);
    const auto* incoming = reinterpret_cast<const uint64_t*>(message.data());
    if (mode == ReceiveMode::Combine)
      kernels::min_exact(image_.keys(region), incoming, pixels, stream_);
    else
      VKI_CUDA_CHECK(cudaMemcpyAsync(image_.keys(region), incoming, message.size(),
                                     cudaMemcpyDeviceToDevice, stream_));
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
    return;
  }
  host_bytes_.resize(message.size());
  VKI_CUDA_CHECK(cudaMemcpyAsync(host_bytes_.data(), message.data(), message.size(),
                                 cudaMemcpyDeviceToHost, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
  image_.receive(region, host_bytes_, codec, mode);
}

}  // namespace vki::cuda
