#include "cuda_interop/cuda_key_image.hpp"

#include <cstring>

#include "cuda_interop/combine_kernels.hpp"
#include "cuda_interop/cuda_check.hpp"
#include "render/key.hpp"

namespace vki::cuda {
namespace {

using composite::Codec;
using composite::ReceiveMode;
using composite::Region;

constexpr size_t kRunHeaderBytes = 8;

// The device-side run table of one sparse message; the checks (and their messages) are
// composite/codec.cpp's decode_sparse, so malformed input fails the same way on every backend.
struct SparseRuns {
  std::vector<uint64_t> first_key, pixel, source;  // first_key has one extra, final entry
};

SparseRuns parse_sparse(std::span<const std::byte> bytes, uint64_t pixels) {
  SparseRuns runs;
  size_t at = 0;
  uint64_t filled = 0, keys = 0;
  do {
    VKI_REQUIRE(bytes.size() - at >= kRunHeaderBytes, Error,
                "sparse codec: stream ends inside a run header at byte " << at);
    uint32_t counts[2];
    std::memcpy(counts, bytes.data() + at, sizeof counts);
    const uint64_t background = counts[0], covered = counts[1];
    at += kRunHeaderBytes;
    VKI_REQUIRE(background + covered <= pixels - filled, Error,
                "sparse codec: run of " << background << " + " << covered << " pixels at pixel "
                                        << filled << " overflows the " << pixels
                                        << "-pixel region");
    VKI_REQUIRE((bytes.size() - at) / 8 >= covered, Error,
                "sparse codec: stream ends inside a run of " << covered << " keys");
    filled += background;
    if (covered > 0) {
      runs.first_key.push_back(keys);
      runs.pixel.push_back(filled);
      runs.source.push_back(at / 8);  // headers and keys are 8 bytes: keys stay word aligned
    }
    filled += covered;
    keys += covered;
    at += covered * 8;
  } while (filled < pixels);
  VKI_REQUIRE(at == bytes.size(), Error,
              "sparse codec: " << bytes.size() - at << " trailing bytes after the region");
  runs.first_key.push_back(keys);
  return runs;
}

void require_length(const char* codec, size_t got, size_t expected) {
  VKI_REQUIRE(got == expected, Error,
              codec << " codec: " << got << " bytes, expected " << expected);
}

}  // namespace

CudaKeyImage::CudaKeyImage(uint64_t* keys, uint32_t width, uint32_t height)
    : keys_(keys), width_(width), height_(height) {
  VKI_REQUIRE(keys != nullptr, Error, "CUDA key image: null key pointer");
  cudaStream_t stream = nullptr;
  VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
  stream_ = stream;
  VKI_CUDA_CHECK(cudaMalloc(&range_, 2 * sizeof(uint32_t)));
}

CudaKeyImage::~CudaKeyImage() {
  cudaStreamSynchronize(stream_);
  cudaFree(scratch_);
  cudaFree(range_);
  cudaStreamDestroy(stream_);
}

uint64_t* CudaKeyImage::keys(Region region) const {
  VKI_REQUIRE(
      region.row_end <= height_, Error,
      "region rows " << region.row_begin << ".." << region.row_end << " outside " << height_);
  return keys_ + uint64_t{region.row_begin} * width_;
}

void* CudaKeyImage::device_scratch(size_t bytes) {
  if (bytes > scratch_bytes_) {
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
    VKI_CUDA_CHECK(cudaFree(scratch_));
    scratch_ = nullptr;
    VKI_CUDA_CHECK(cudaMalloc(&scratch_, bytes));
    scratch_bytes_ = bytes;
  }
  return scratch_;
}

void CudaKeyImage::read(Region region, std::span<uint64_t> out) {
  VKI_REQUIRE(out.size() == pixels(region), Error, "read of a region into a span of another size");
  VKI_CUDA_CHECK(
      cudaMemcpyAsync(out.data(), keys(region), out.size_bytes(), cudaMemcpyDeviceToHost, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
}

void CudaKeyImage::receive(Region region, std::span<const std::byte> message,
                           const composite::PixelCodec& codec, ReceiveMode mode) {
  uint64_t* dst = keys(region);
  const uint64_t n = pixels(region);
  const bool combine = mode == ReceiveMode::Combine;
  switch (codec.codec()) {
    case Codec::Exact:
      require_length("exact", message.size(), n * 8);
      if (combine) {
        void* incoming = device_scratch(message.size());
        VKI_CUDA_CHECK(cudaMemcpyAsync(incoming, message.data(), message.size(),
                                       cudaMemcpyHostToDevice, stream_));
        kernels::min_exact(dst, static_cast<const uint64_t*>(incoming), n, stream_);
      } else {
        VKI_CUDA_CHECK(
            cudaMemcpyAsync(dst, message.data(), message.size(), cudaMemcpyHostToDevice, stream_));
      }
      break;
    case Codec::Sparse:
      receive_sparse(dst, n, message, mode);
      break;
    case Codec::Compact: {
      // Host decode (PixelCodec holds the agreed range privately), device combine.
      host_keys_.resize(n);
      codec.decode(message, host_keys_);
      void* incoming = combine ? device_scratch(n * 8) : dst;
      VKI_CUDA_CHECK(
          cudaMemcpyAsync(incoming, host_keys_.data(), n * 8, cudaMemcpyHostToDevice, stream_));
      if (combine) kernels::min_exact(dst, static_cast<const uint64_t*>(incoming), n, stream_);
      break;
    }
  }
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
}

void CudaKeyImage::receive_sparse(uint64_t* dst, uint64_t pixels,
                                  std::span<const std::byte> message, ReceiveMode mode) {
  const SparseRuns runs = parse_sparse(message, pixels);
  const uint64_t run_count = runs.pixel.size();
  const size_t table_bytes = (3 * run_count + 1) * 8;
  const size_t message_bytes = (message.size() + 7) / 8 * 8;
  auto* base = static_cast<std::byte*>(device_scratch(message_bytes + table_bytes));
  auto* first_key = reinterpret_cast<uint64_t*>(base + message_bytes);
  uint64_t* pixel = first_key + run_count + 1;
  uint64_t* source = pixel + run_count;
  VKI_CUDA_CHECK(
      cudaMemcpyAsync(base, message.data(), message.size(), cudaMemcpyHostToDevice, stream_));
  VKI_CUDA_CHECK(cudaMemcpyAsync(first_key, runs.first_key.data(), (run_count + 1) * 8,
                                 cudaMemcpyHostToDevice, stream_));
  VKI_CUDA_CHECK(
      cudaMemcpyAsync(pixel, runs.pixel.data(), run_count * 8, cudaMemcpyHostToDevice, stream_));
  VKI_CUDA_CHECK(
      cudaMemcpyAsync(source, runs.source.data(), run_count * 8, cudaMemcpyHostToDevice, stream_));
  const bool combine = mode == ReceiveMode::Combine;
  // Background is all ones in every byte, so a memset fills it.
  static_assert(kBackgroundKey == ~uint64_t{0});
  if (!combine) VKI_CUDA_CHECK(cudaMemsetAsync(dst, 0xFF, pixels * 8, stream_));
  kernels::scatter_sparse(dst, reinterpret_cast<const uint64_t*>(base), first_key, pixel, source,
                          static_cast<uint32_t>(run_count), runs.first_key.back(), combine,
                          stream_);
}

void CudaKeyImage::quantize(const composite::PixelCodec& codec) {
  if (codec.codec() != Codec::Compact) return;
  // On the host for now, for the same reason as compact receives.
  host_keys_.resize(uint64_t{width_} * height_);
  read(Region{0, height_}, host_keys_);
  codec.quantize(host_keys_);
  VKI_CUDA_CHECK(cudaMemcpyAsync(keys_, host_keys_.data(), host_keys_.size() * 8,
                                 cudaMemcpyHostToDevice, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
}

composite::DepthRange CudaKeyImage::depth_range() {
  const uint32_t initial[2] = {0xFFFFFFFFu, 0};
  uint32_t codes[2];
  VKI_CUDA_CHECK(cudaMemcpyAsync(range_, initial, sizeof initial, cudaMemcpyHostToDevice, stream_));
  kernels::depth_range(keys_, uint64_t{width_} * height_, range_, stream_);
  VKI_CUDA_CHECK(cudaMemcpyAsync(codes, range_, sizeof codes, cudaMemcpyDeviceToHost, stream_));
  VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
  if (codes[0] > codes[1])  // no finite depth: as composite::depth_range of all background
    return composite::depth_range(std::span<const uint64_t>());
  return {kernels::depth_of_code(codes[0]), kernels::depth_of_code(codes[1])};
}

}  // namespace vki::cuda
