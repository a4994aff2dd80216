#include "composite/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/key.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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

RoundStats run_round(Transport& transport, KeyImage& image, const Round& round, int tag,
                     const PixelCodec& codec, bool skip_background) {
  Clock::time_point start = Clock::now();
  RoundStats stats;
  std::vector<Request> requests;
  std::vector<std::vector<std::byte>> buffers;
  requests.reserve(round.receives.size() + round.sends.size());
  buffers.reserve(round.receives.size() + round.sends.size());
  for (const Receive& r : round.receives) {
    buffers.emplace_back(codec.max_encoded_bytes(image.pixels(r.region)));
    requests.push_back(transport.receive(r.peer, tag, buffers.back()));
  }
  std::vector<uint64_t> keys;
  for (const Send& s : round.sends) {
    keys.resize(image.pixels(s.region));
    image.read(s.region, keys);
    buffers.emplace_back();
    bool background = skip_background && std::all_of(keys.begin(), keys.end(), [](uint64_t k) {
                        return k == kBackgroundKey;
                      });
    if (!background) codec.encode(keys, buffers.back());
    stats.bytes_sent += buffers.back().size();
    stats.messages_sent++;
    stats.empty_messages_sent += background;
    requests.push_back(transport.send(s.peer, tag, buffers.back()));
  }
  for (size_t remaining = requests.size(); remaining > 0; --remaining) {
    Completion done = transport.wait_any(requests);
    if (done.index >= round.receives.size()) continue;  // a send finished
    const Receive& r = round.receives[done.index];
    stats.bytes_received += done.bytes;
    if (done.bytes == 0 && r.mode == ReceiveMode::Combine) continue;  // all background
    image.receive(r.region, std::span(buffers[done.index]).first(done.bytes), codec, r.mode);
    stats.pixels_combined += image.pixels(r.region);
  }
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

CompositeStats run_composite(Transport& transport, KeyImage& image, const CompositeOptions& options,
                             bool image_is_empty) {
  Clock::time_point start = Clock::now();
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

  CompositeStats stats;
  stats.participants = static_cast<int>(active.size());
  int tag = 0;
  for (const Round& round : schedule.rounds)
    stats.rounds.push_back(run_round(transport, image, round, tag++, codec, true));
  stats.final_region = schedule.final_region;
  if (options.gather && ranks > 1) {
    // Every rank's final region follows from the same pure schedule function: no messages.
    std::vector<Region> finals(ranks);
    for (int r = 0; r < ranks; ++r)
      finals[r] = schedule_among(active, r, image.height(), options).final_region;
    // Copies must carry background too, so the gather never skips. Rows no rank owns (every
    // rank dropped out) stay as the root has them: background.
    stats.rounds.push_back(run_round(transport, image, gather_round(finals, rank, options.root),
                                     kGatherTag, codec, false));
    stats.final_region = rank == options.root ? Region{0, image.height()} : Region{};
  }
  stats.total_ms = ms_since(start);
  return stats;
}

}  // namespace vki::composite
