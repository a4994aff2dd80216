// The CUDA combine backend against the CPU reference, bit for bit: every codec and receive mode
// on random key images, malformed messages failing with the CPU's message, the depth range, the
// compact kernels against PixelCodec, and whole composites through the executor on virtual
// ranks. Skipped without a CUDA device.
#include <cuda_runtime.h>

#include <mutex>
#include <random>

#include "composite/executor.hpp"
#include "composite/local_transport.hpp"
#include "cuda_interop/combine_kernels.hpp"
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

constexpr uint32_t kWidth = 97, kHeight = 61;  // odd sizes: unaligned regions and tails

std::vector<uint64_t> random_keys(uint64_t seed, uint64_t count, int background_percent = 40) {
  std::mt19937_64 rng(seed);
  std::vector<uint64_t> keys(count, kBackgroundKey);
  for (auto& k : keys) {
    if (static_cast<int>(rng() % 100) < background_percent) continue;
    const float depth = 1.0f + static_cast<float>(rng() % 4096) * (1.0f / 64);
    k = make_key(depth, static_cast<uint32_t>(rng()));
  }
  return keys;
}

// Device memory holding `keys`, freed on scope exit.
class DeviceKeys {
 public:
  explicit DeviceKeys(const std::vector<uint64_t>& keys)
      : data_(upload_to_device(keys)), count_(keys.size()) {}
  ~DeviceKeys() { cudaFree(data_); }
  uint64_t* data() const { return data_; }
  std::vector<uint64_t> host() const {
    std::vector<uint64_t> keys(count_);
    EXPECT_EQ(cudaMemcpy(keys.data(), data_, count_ * 8, cudaMemcpyDeviceToHost), cudaSuccess);
    return keys;
  }

 private:
  uint64_t* data_;
  uint64_t count_;
};

size_t first_mismatch(const std::vector<uint64_t>& a, const std::vector<uint64_t>& b) {
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (a[i] != b[i]) return i;
  return a.size() == b.size() ? SIZE_MAX : std::min(a.size(), b.size());
}

class CudaCombine : public ::testing::TestWithParam<Codec> {
 protected:
  void SetUp() override { VKI_SKIP_WITHOUT_CUDA(); }
};

TEST_P(CudaCombine, ReceiveMatchesCpuForEveryModeAndRegion) {
  const Codec codec_kind = GetParam();
  const std::vector<uint64_t> mine = random_keys(1, uint64_t{kWidth} * kHeight);
  const std::vector<uint64_t> theirs = random_keys(2, uint64_t{kWidth} * kHeight, 70);
  const composite::DepthRange range{1.0f, 70.0f};
  const PixelCodec codec(codec_kind, range);
  for (ReceiveMode mode : {ReceiveMode::Combine, ReceiveMode::Copy}) {
    for (Region region : {Region{0, kHeight}, Region{3, 17}, Region{60, 61}, Region{5, 5}}) {
      CpuKeyImage cpu(kWidth, kHeight, mine);
      DeviceKeys device(mine);
      cuda::CudaKeyImage gpu(device.data(), kWidth, kHeight);
      cpu.quantize(codec);
      gpu.quantize(codec);
      std::vector<uint64_t> sent(cpu.pixels(region));
      CpuKeyImage sender(kWidth, kHeight, theirs);
      sender.quantize(codec);
      sender.read(region, sent);
      std::vector<std::byte> message;
      codec.encode(sent, message);
      cpu.receive(region, message, codec, mode);
      gpu.receive(region, message, codec, mode);
      const std::vector<uint64_t> got = device.host();
      const size_t at = first_mismatch(got, cpu.keys());
      EXPECT_EQ(at, SIZE_MAX) << composite::codec_name(codec_kind) << " "
                              << (mode == ReceiveMode::Combine ? "combine" : "copy") << " rows "
                              << region.row_begin << ".." << region.row_end
                              << ": first differing pixel " << at;
    }
  }
}

TEST_P(CudaCombine, WholeCompositeMatchesCpuOnVirtualRanks) {
  const Codec codec = GetParam();
  for (int ranks : {1, 2, 3, 4, 5, 8}) {
    for (composite::Strategy strategy :
         {composite::Strategy::DirectSend, composite::Strategy::BinarySwap,
          composite::Strategy::BinaryTree}) {
      std::vector<std::vector<uint64_t>> cpu_result(ranks), gpu_result(ranks);
      composite::CompositeOptions options;
      options.strategy = strategy;
      options.codec = codec;
      for (bool on_gpu : {false, true}) {
        composite::run_local_ranks(ranks, [&](composite::Transport& t) {
          std::vector<uint64_t> keys = random_keys(100 + t.rank(), uint64_t{kWidth} * kHeight);
          composite::CompositeBuffers buffers;
          if (on_gpu) {
            DeviceKeys device(keys);
            cuda::CudaKeyImage image(device.data(), kWidth, kHeight);
            composite::run_composite(t, image, options, buffers);
            gpu_result[t.rank()] = device.host();
          } else {
            CpuKeyImage image(kWidth, kHeight, std::move(keys));
            composite::run_composite(t, image, options, buffers);
            cpu_result[t.rank()] = image.keys();
          }
        });
      }
      EXPECT_EQ(first_mismatch(gpu_result[0], cpu_result[0]), SIZE_MAX)
          << composite::codec_name(codec) << " " << composite::strategy_name(strategy)
          << " P=" << ranks << ": the root's composite differs from the CPU combine";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, CudaCombine,
                         ::testing::Values(Codec::Exact, Codec::Sparse, Codec::Compact),
                         [](const auto& info) { return composite::codec_name(info.param); });

class CudaCombineDetails : public ::testing::Test {
 protected:
  void SetUp() override { VKI_SKIP_WITHOUT_CUDA(); }
};

TEST_F(CudaCombineDetails, MalformedSparseFailsLikeTheCpu) {
  const std::vector<uint64_t> keys = random_keys(3, uint64_t{kWidth} * kHeight);
  const PixelCodec codec(Codec::Sparse);
  std::vector<std::byte> message;
  codec.encode(std::span(keys).first(kWidth), message);
  for (size_t cut : {size_t{3}, message.size() - 4}) {
    std::span<const std::byte> broken = std::span(message).first(cut);
    std::string cpu_error, gpu_error;
    CpuKeyImage cpu(kWidth, kHeight, keys);
    DeviceKeys device(keys);
    cuda::CudaKeyImage gpu(device.data(), kWidth, kHeight);
    try {
      cpu.receive({0, 1}, broken, codec, ReceiveMode::Combine);
    } catch (const Error& e) {
      cpu_error = e.what();
    }
    try {
      gpu.receive({0, 1}, broken, codec, ReceiveMode::Combine);
    } catch (const Error& e) {
      gpu_error = e.what();
    }
    EXPECT_FALSE(cpu_error.empty());
    EXPECT_EQ(gpu_error, cpu_error) << "message cut to " << cut << " bytes";
  }
}

TEST_F(CudaCombineDetails, DepthRangeMatchesCpu) {
  for (int background : {0, 40, 100}) {
    const std::vector<uint64_t> keys = random_keys(4, uint64_t{kWidth} * kHeight, background);
    DeviceKeys device(keys);
    cuda::CudaKeyImage gpu(device.data(), kWidth, kHeight);
    const composite::DepthRange want = composite::depth_range(keys), got = gpu.depth_range();
    EXPECT_EQ(got.lo, want.lo) << background << "% background";
    EXPECT_EQ(got.hi, want.hi) << background << "% background";
  }
}

TEST_F(CudaCombineDetails, CompactKernelsMatchPixelCodec) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const float lo = 0.5f + static_cast<float>(rng() % 1000) / 7, hi = lo + 1e-3f + (rng() % 5000);
    const PixelCodec codec(Codec::Compact, {lo, hi});
    const cuda::kernels::Lattice lattice = cuda::kernels::make_lattice(lo, hi);
    std::vector<uint64_t> keys = random_keys(10 + trial, 4099, 20);
    DeviceKeys device(keys);
    cuda::kernels::quantize_compact(device.data(), keys.size(), lattice, nullptr);
    std::vector<uint64_t> want = keys;
    codec.quantize(want);
    EXPECT_EQ(first_mismatch(device.host(), want), SIZE_MAX)
        << "quantize, range " << lo << ".." << hi;

    std::vector<std::byte> words;
    codec.encode(want, words);
    uint32_t* device_words = nullptr;
    ASSERT_EQ(cudaMalloc(&device_words, words.size()), cudaSuccess);
    cuda::kernels::encode_compact(device_words, device.data(), keys.size(), lattice, nullptr);
    std::vector<std::byte> got_words(words.size());
    ASSERT_EQ(cudaMemcpy(got_words.data(), device_words, words.size(), cudaMemcpyDeviceToHost),
              cudaSuccess);
    EXPECT_EQ(got_words, words) << "encode, range " << lo << ".." << hi;

    std::vector<uint64_t> base = random_keys(50 + trial, keys.size(), 30);
    DeviceKeys target(base);
    uint32_t* bad = nullptr;
    ASSERT_EQ(cudaMalloc(&bad, 4), cudaSuccess);
    ASSERT_EQ(cudaMemset(bad, 0, 4), cudaSuccess);
    cuda::kernels::decode_compact(target.data(), device_words, keys.size(), lattice, true, bad,
                                  nullptr);
    codec.decode_combine(words, base);
    uint32_t bad_word = 1;
    ASSERT_EQ(cudaMemcpy(&bad_word, bad, 4, cudaMemcpyDeviceToHost), cudaSuccess);
    EXPECT_EQ(bad_word, 0u);
    EXPECT_EQ(first_mismatch(target.host(), base), SIZE_MAX)
        << "decode, range " << lo << ".." << hi;
    cudaFree(bad);
    cudaFree(device_words);
  }
}

}  // namespace
}  // namespace vki::test
