#include "composite/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "render/key.hpp"
#include "util/clock.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

// The agreed compact depth range: the union of every rank's range.
DepthRange agree_depth_range(Transport& transport, KeyImage& image) {
  DepthRange mine = image.depth_range();
  char text[64];
  std::snprintf(text, sizeof text, "%a %a", mine.lo, mine.hi);
  DepthRange all{INFINITY, -INFINITY};
  for (const std::string& value : transport.all_gather(text)) {
    float lo = 0, hi = 0;
    VKI_REQUIRE(std::sscanf(value.c_str(), "%a %a", &lo, &hi) == 2, Error,
                "compact depth range: malformed '" << value << "'");
    all.lo = std::min(all.lo, lo);
    all.hi = std::max(all.hi, hi);
  }
  if (!(all.lo <= all.hi)) all = {0, 1};  // every image is background
  return all;
}

// Host messages, for host transports over any combine backend: the keys of a sent region are
// read out and encoded here; received messages go to KeyImage::receive. Exact messages are the
// keys themselves, so they are read straight into the message.
class HostMessages : public MessageStore {
 public:
  HostMessages(KeyImage& image, CompositeBuffers& buffers) : image_(image), buffers_(buffers) {
    buffers_.recycle();  // a composite that threw left its last round's buffers taken
  }
  std::span<std::byte> receive_buffer(size_t bytes) override { return buffers_.take_bytes(bytes); }
  std::span<const std::byte> encode(Region region, const PixelCodec& codec,
                                    bool skip_background) override {
    std::span<uint64_t> keys = buffers_.take_keys(image_.pixels(region));
    image_.read(region, keys);
    if (skip_background &&
        std::all_of(keys.begin(), keys.end(), [](uint64_t k) { return k == kBackgroundKey; }))
      return {};
    if (codec.codec() == Codec::Exact) return std::as_bytes(keys);
    std::span<std::byte> out = buffers_.take_bytes(codec.max_encoded_bytes(keys.size()));
    return out.first(codec.encode(keys, out));
  }
  void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
               ReceiveMode mode) override {
    image_.receive(region, message, codec, mode);
  }
  void end_round() override { buffers_.recycle(); }

 private:
  KeyImage& image_;
  CompositeBuffers& buffers_;
};

// The messages a transport can carry: host ones, or the backend's device messages for a GPU
// transport; a backend without them is an error on every rank.
std::unique_ptr<MessageStore> message_store(Transport& transport, KeyImage& image,
                                            CompositeBuffers& buffers) {
  if (transport.memory() == MessageMemory::Host)
    return std::make_unique<HostMessages>(image, buffers);
  std::unique_ptr<MessageStore> store;
  collectively(transport, "opening device messages", [&] {
    store = image.device_messages();
    VKI_REQUIRE(store != nullptr, UsageError,
                "the " << transport.name() << " transport moves device memory, but the "
                       << image.backend()
                       << " combine keeps its keys elsewhere: composite with the CUDA combine "
                          "(--pipeline ggg)");
  });
  return store;
}

RoundStats run_round(Transport& transport, MessageStore& messages, KeyImage& image,
                     const Round& round, int tag, const PixelCodec& codec, bool skip_background) {
  Clock::time_point start = Clock::now();
  RoundStats stats;
  std::vector<Request> requests;
  std::vector<std::span<std::byte>> received;
  requests.reserve(round.receives.size() + round.sends.size());
  for (const Receive& r : round.receives) {
    received.push_back(messages.receive_buffer(codec.max_encoded_bytes(image.pixels(r.region))));
    requests.push_back(transport.receive(r.peer, tag, received.back()));
  }
  for (const Send& s : round.sends) {
    std::span<const std::byte> message = messages.encode(s.region, codec, skip_background);
    stats.bytes_sent += message.size();
    stats.messages_sent++;
    stats.empty_messages_sent += message.empty();
    requests.push_back(transport.send(s.peer, tag, message));
  }
  for (size_t remaining = requests.size(); remaining > 0; --remaining) {
    Completion done = transport.wait_any(requests);
    if (done.index >= round.receives.size()) continue;  // a send finished
    const Receive& r = round.receives[done.index];
    stats.bytes_received += done.bytes;
    if (done.bytes == 0 && r.mode == ReceiveMode::Combine) continue;  // all background
    Clock::time_point combine_start = Clock::now();
    messages.receive(r.region, received[done.index].first(done.bytes), codec, r.mode);
    stats.combine_ms += ms_since(combine_start);
    stats.pixels_combined += image.pixels(r.region);
  }
  messages.end_round();
  stats.ms = ms_since(start);
  return stats;
}

}  // namespace

uint64_t CompositeStats::bytes_sent() const {
  uint64_t total = 0;
  for (const auto& r : rounds) total += r.bytes_sent;
  return total;
}

uint64_t CompositeStats::bytes_received() const {
  uint64_t total = 0;
  for (const auto& r : rounds) total += r.bytes_received;
  return total;
}

namespace {

constexpr int kGatherTag = 1 << 20;  // above any round index

// The ranks that take part. A rank whose image is known to be empty contributes nothing to the
// min, so it can drop out and the schedule runs over the others, renumbered — when the strategy
// allows: given radix factors fix the rank count, and tiled output (no gather) needs every rank.
std::vector<int> participants(Transport& transport, bool image_is_empty,
                              const CompositeOptions& options) {
  std::vector<int> ranks(transport.size());
  for (int r = 0; r < transport.size(); ++r) ranks[r] = r;
  if (!options.drop_empty_ranks || !options.strategy_options.radix.empty() || !options.gather)
    return ranks;
  std::vector<std::string> flags = transport.all_gather(image_is_empty ? "0" : "1");
  std::vector<int> active;
  for (int r = 0; r < transport.size(); ++r)
    if (flags[r] == "1") active.push_back(r);
  return active;
}

// Rank `rank`'s schedule among `active`, with peers translated back to transport ranks; an
// inactive rank has nothing to do.
Schedule schedule_among(const std::vector<int>& active, int rank, uint32_t height,
                        const CompositeOptions& options) {
  auto at = std::find(active.begin(), active.end(), rank);
  if (at == active.end()) return {};
  Schedule s =
      make_schedule(options.strategy, static_cast<int>(active.size()),
                    static_cast<int>(at - active.begin()), height, options.strategy_options);
  for (Round& round : s.rounds) {
    for (Send& send : round.sends) send.peer = active[send.peer];
    for (Receive& receive : round.receives) receive.peer = active[receive.peer];
  }
  return s;
}

}  // namespace

Strategy strategy_for(const Transport& transport, const CompositeOptions& options) {
  if (options.strategy == Strategy::Auto && transport.latency_bound()) return Strategy::BinaryTree;
  return options.strategy;
}

CompositeStats run_composite(Transport& transport, KeyImage& image, const CompositeOptions& asked,
                             CompositeBuffers& buffers, bool image_is_empty) {
  Clock::time_point start = Clock::now();
  CompositeOptions options = asked;
  options.strategy = strategy_for(transport, asked);
  const int ranks = transport.size(), rank = transport.rank();
  VKI_REQUIRE(options.root >= 0 && options.root < ranks, UsageError,
              "compositing root " << options.root << " is not a rank of " << ranks);
  // Validate the strategy for the full rank count, so a bad --radix fails the same everywhere.
  make_schedule(options.strategy, ranks, rank, image.height(), options.strategy_options);
  const std::vector<int> active = participants(transport, image_is_empty, options);
  Schedule schedule = schedule_among(active, rank, image.height(), options);

  DepthRange range;
  if (options.codec == Codec::Compact) range = agree_depth_range(transport, image);
  PixelCodec codec(options.codec, range);
  if (options.codec == Codec::Compact) image.quantize(codec);

  std::unique_ptr<MessageStore> messages = message_store(transport, image, buffers);
  CompositeStats stats;
  stats.participants = static_cast<int>(active.size());
  // Auto without a latency-bound transport is radix-k with automatic factors (schedule.hpp).
  stats.strategy = options.strategy == Strategy::Auto ? Strategy::RadixK : options.strategy;
  int tag = 0;
  for (const Round& round : schedule.rounds)
    stats.rounds.push_back(run_round(transport, *messages, image, round, tag++, codec, true));
  stats.final_region = schedule.final_region;
  if (options.gather && ranks > 1) {
    // Every rank's final region follows from the same pure schedule function: no messages.
    std::vector<Region> finals(ranks);
    for (int r = 0; r < ranks; ++r)
      finals[r] = schedule_among(active, r, image.height(), options).final_region;
    // Copies must carry background too, so the gather never skips. Rows no rank owns (every
    // rank dropped out) stay as the root has them: background.
    stats.rounds.push_back(run_round(transport, *messages, image,
                                     gather_round(finals, rank, options.root), kGatherTag, codec,
                                     false));
    stats.final_region = rank == options.root ? Region{0, image.height()} : Region{};
  }
  stats.total_ms = ms_since(start);
  return stats;
}

}  // namespace vki::composite
