// CudaKeyImage's device messages (the GPU transports' side of the executor), against the host
// path bit for bit: each codec's device message holds exactly the bytes PixelCodec::encode makes,
// an all-background region is an empty message, and a device message received in combine or copy
// mode leaves the image as CpuKeyImage::receive does. Skipped without a CUDA device.
#include <cuda_runtime.h>

#include <random>

#include "cuda_interop/cuda_key_image.hpp"
#include "render/key.hpp"
#include "tests/gpu/gpu_test.hpp"

namespace vki::test {
namespace {

using composite::Codec;
using composite::CpuKeyImage;
using composite::PixelCodec;
using composite::ReceiveMode;
using composite::Region;

constexpr uint32_t kWidth = 53, kHeight = 37;

// Rows 30.. stay background.
std::vector<uint64_t> random_keys(uint64_t seed, int background_percent) {
  std::mt19937_64 rng(seed);
  std::vector<uint64_t> keys(uint64_t{kWidth} * kHeight, kBackgroundKey);
  for (uint64_t i = 0; i < keys.size(); ++i) {
    if (i / kWidth >= 30 || static_cast<int>(rng() % 100) < background_percent) continue;
    keys[i] = make_key(1.0f + static_cast<float>(rng() % 512) / 16, static_cast<uint32_t>(rng()));
  }
  return keys;
}

struct DeviceImage {
  explicit DeviceImage(const std::vector<uint64_t>& keys) {
    data = upload_to_device(keys);
    image = std::make_unique<cuda::CudaKeyImage>(data, kWidth, kHeight);
  }
  ~DeviceImage() {
    image.reset();
    cudaFree(data);
  }
  std::vector<uint64_t> host() const {
    std::vector<uint64_t> keys(uint64_t{kWidth} * kHeight);
    EXPECT_EQ(cudaMemcpy(keys.data(), data, keys.size() * 8, cudaMemcpyDeviceToHost), cudaSuccess);
    return keys;
  }
  uint64_t* data = nullptr;
  std::unique_ptr<cuda::CudaKeyImage> image;
};

std::vector<std::byte> to_host(std::span<const std::byte> device) {
  std::vector<std::byte> bytes(device.size());
  if (!bytes.empty()) {
    EXPECT_EQ(cudaMemcpy(bytes.data(), device.data(), bytes.size(), cudaMemcpyDeviceToHost),
              cudaSuccess);
  }
  return bytes;
}

class DeviceMessages : public ::testing::TestWithParam<Codec> {
 protected:
  void SetUp() override { VKI_SKIP_WITHOUT_CUDA(); }
};

TEST_P(DeviceMessages, EncodeAndReceiveMatchTheHostPath) {
  const std::vector<uint64_t> mine = random_keys(5, 50), theirs = random_keys(6, 60);
  const PixelCodec codec(GetParam(), {1.0f, 33.0f});
  DeviceImage sender(theirs);
  std::unique_ptr<composite::MessageStore> out = sender.image->device_messages();
  ASSERT_NE(out, nullptr);
  for (ReceiveMode mode : {ReceiveMode::Combine, ReceiveMode::Copy}) {
    for (Region region : {Region{0, kHeight}, Region{2, 11}, Region{36, 37}}) {
      std::vector<uint64_t> region_keys(uint64_t{region.rows()} * kWidth);
      CpuKeyImage(kWidth, kHeight, theirs).read(region, region_keys);
      std::vector<std::byte> expected;
      codec.encode(region_keys, expected);
      // Background regions are skipped only when asked: the gather sends them.
      const std::span<const std::byte> message = out->encode(region, codec, false);
      EXPECT_EQ(to_host(message), expected) << "region " << region.row_begin;

      DeviceImage receiver(mine);
      std::unique_ptr<composite::MessageStore> in = receiver.image->device_messages();
      std::span<std::byte> buffer = in->receive_buffer(codec.max_encoded_bytes(region_keys.size()));
      ASSERT_LE(message.size(), buffer.size());
      ASSERT_EQ(cudaMemcpy(buffer.data(), message.data(), message.size(), cudaMemcpyDefault),
                cudaSuccess);
      // A device-to-device cudaMemcpy returns before it is done; receive() runs on another stream.
      ASSERT_EQ(cudaDeviceSynchronize(), cudaSuccess);
      in->receive(region, buffer.first(message.size()), codec, mode);
      CpuKeyImage cpu(kWidth, kHeight, mine);
      cpu.receive(region, expected, codec, mode);
      EXPECT_TRUE(receiver.host() == cpu.keys()) << "region " << region.row_begin;
      in->end_round();
      out->end_round();
    }
  }
  EXPECT_TRUE(out->encode(Region{30, kHeight}, codec, true).empty());
  EXPECT_FALSE(out->encode(Region{29, kHeight}, codec, true).empty());
}

INSTANTIATE_TEST_SUITE_P(Codecs, DeviceMessages,
                         ::testing::Values(Codec::Exact, Codec::Sparse, Codec::Compact),
                         [](const auto& info) { return std::string(codec_name(info.param)); });

}  // namespace
}  // namespace vki::test
