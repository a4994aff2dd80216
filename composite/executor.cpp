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

CompositeStats run_composite(Transport& transport, KeyImage& image,
                             const CompositeOptions& options) {
  Clock::time_point start = Clock::now();
  const int ranks = transport.size(), rank = transport.rank();
  VKI_REQUIRE(options.root >= 0 && options.root < ranks, UsageError,
              "compositing root " << options.root << " is not a rank of " << ranks);
  Schedule schedule =
      make_schedule(options.strategy, ranks, rank, image.height(), options.strategy_options);

  DepthRange range;
  if (options.codec == Codec::Compact) range = agree_depth_range(transport, image);
  PixelCodec codec(options.codec, range);
  if (options.codec == Codec::Compact) image.quantize(codec);

  CompositeStats stats;
  int tag = 0;
  for (const Round& round : schedule.rounds)
    stats.rounds.push_back(run_round(transport, image, round, tag++, codec, true));
  stats.final_region = schedule.final_region;
  if (options.gather && ranks > 1) {
    // Every rank's final region follows from the same pure schedule function: no messages.
    std::vector<Region> finals(ranks);
    for (int r = 0; r < ranks; ++r)
      finals[r] = r == rank ? schedule.final_region
                            : make_schedule(options.strategy, ranks, r, image.height(),
                                            options.strategy_options)
                                  .final_region;
    // Copies must carry background too, so the gather never skips.
    stats.rounds.push_back(
        run_round(transport, image, gather_round(finals, rank, options.root), tag, codec, false));
    stats.final_region = rank == options.root ? Region{0, image.height()} : Region{};
  }
  stats.total_ms = ms_since(start);
  return stats;
}

}  // namespace vki::composite
