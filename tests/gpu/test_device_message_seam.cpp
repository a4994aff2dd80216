// The executor's seam for GPU transports, without a GPU: over a transport whose messages live in
// "device" memory, the executor makes and consumes every message through the image's
// MessageStore (here one in host memory standing in for device memory) and composites the same
// bits as over a host transport; an image without device messages is refused on every rank.
#include <gtest/gtest.h>

#include <mutex>
#include <random>

#include "composite/executor.hpp"
#include "composite/local_transport.hpp"
#include "render/key.hpp"
#include "tests/support/forwarding_transport.hpp"

namespace vki::composite {
namespace {

// The local transport claiming device memory: it copies bytes like any host transport, which is
// all the executor may rely on.
class DeviceClaimingTransport : public test::ForwardingTransport {
 public:
  using ForwardingTransport::ForwardingTransport;
  const char* name() const override { return "fake-device"; }
  MessageMemory memory() const override { return MessageMemory::Device; }
};

struct StoreCounts {
  int encodes = 0, receives = 0, rounds = 0;
};

// Device messages of a CPU image, with slots reused round after round like the CUDA store.
class SlotMessages : public MessageStore {
 public:
  SlotMessages(CpuKeyImage& image, StoreCounts& counts) : image_(image), counts_(counts) {}
  std::span<std::byte> receive_buffer(size_t bytes) override {
    std::vector<std::byte>& slot = next_slot();
    slot.resize(bytes);
    return slot;
  }
  std::span<const std::byte> encode(Region region, const PixelCodec& codec,
                                    bool skip_background) override {
    counts_.encodes++;
    std::vector<uint64_t> keys(image_.pixels(region));
    image_.read(region, keys);
    std::vector<std::byte>& slot = next_slot();
    slot.clear();
    bool background = true;
    for (uint64_t k : keys) background = background && k == kBackgroundKey;
    if (!(skip_background && background)) codec.encode(keys, slot);
    return slot;
  }
  void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
               ReceiveMode mode) override {
    counts_.receives++;
    image_.receive(region, message, codec, mode);
  }
  void end_round() override {
    counts_.rounds++;
    next_ = 0;
  }

 private:
  std::vector<std::byte>& next_slot() {
    if (next_ == slots_.size()) slots_.emplace_back(std::make_unique<std::vector<std::byte>>());
    return *slots_[next_++];
  }
  CpuKeyImage& image_;
  StoreCounts& counts_;
  std::vector<std::unique_ptr<std::vector<std::byte>>> slots_;
  size_t next_ = 0;
};

class DeviceMessageImage : public CpuKeyImage {
 public:
  DeviceMessageImage(uint32_t w, uint32_t h, std::vector<uint64_t> keys, StoreCounts& counts)
      : CpuKeyImage(w, h, std::move(keys)), counts_(counts) {}
  std::unique_ptr<MessageStore> device_messages() override {
    return std::make_unique<SlotMessages>(*this, counts_);
  }

 private:
  StoreCounts& counts_;
};

std::vector<uint64_t> image_of(int rank, uint32_t w, uint32_t h) {
  std::mt19937_64 rng(77 + rank);
  std::vector<uint64_t> keys(uint64_t{w} * h, kBackgroundKey);
  for (uint64_t i = 0; i < keys.size(); ++i)
    if (i / w % 3 != 1 && rng() % 10 < 5)  // every third row background: empty messages
      keys[i] = make_key(1.0f + static_cast<float>(rng() % 8), static_cast<uint32_t>(rng()));
  return keys;
}

std::vector<uint64_t> composite(int ranks, Codec codec, Strategy strategy, bool device,
                                StoreCounts& counts) {
  const uint32_t w = 19, h = 13;
  std::vector<uint64_t> root;
  std::mutex mutex;
  run_local_ranks(ranks, [&](Transport& local) {
    DeviceClaimingTransport claiming(local);
    DeviceMessageImage image(w, h, image_of(local.rank(), w, h), counts);
    CompositeOptions options;
    options.codec = codec;
    options.strategy = strategy;
    CompositeBuffers buffers;
    run_composite(device ? static_cast<Transport&>(claiming) : local, image, options, buffers);
    std::lock_guard lock(mutex);
    if (local.rank() == 0) root = image.keys();
  });
  return root;
}

TEST(DeviceMessageSeam, DeviceMessagesCompositeTheSameBitsAsHostMessages) {
  for (Codec codec : {Codec::Exact, Codec::Sparse, Codec::Compact})
    for (Strategy strategy : {Strategy::DirectSend, Strategy::BinarySwap, Strategy::BinaryTree})
      for (int ranks : {1, 2, 3, 4, 5}) {
        StoreCounts host_counts, device_counts;
        const auto host = composite(ranks, codec, strategy, false, host_counts);
        const auto device = composite(ranks, codec, strategy, true, device_counts);
        EXPECT_EQ(host, device) << codec_name(codec) << " " << strategy_name(strategy)
                                << " P=" << ranks;
        EXPECT_EQ(host_counts.encodes, 0) << "host transports encode in the executor";
        if (ranks > 1) {
          EXPECT_GT(device_counts.encodes, 0);
          EXPECT_GT(device_counts.receives, 0);
          EXPECT_GT(device_counts.rounds, 0);
        }
      }
}

TEST(DeviceMessageSeam, AnImageWithoutDeviceMessagesIsRefusedOnEveryRank) {
  std::vector<std::string> errors(3);
  std::mutex mutex;
  run_local_ranks(3, [&](Transport& local) {
    DeviceClaimingTransport claiming(local);
    CpuKeyImage image(8, 6, image_of(local.rank(), 8, 6));
    CompositeBuffers buffers;
    try {
      run_composite(claiming, image, CompositeOptions{}, buffers);
    } catch (const CollectiveError& e) {
      std::lock_guard lock(mutex);
      errors[local.rank()] = e.what();
    }
  });
  for (const std::string& e : errors) {
    EXPECT_NE(e.find("fake-device transport moves device memory"), std::string::npos) << e;
    EXPECT_NE(e.find("cpu combine"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace vki::composite
