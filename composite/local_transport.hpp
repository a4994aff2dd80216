// The `local` transport: P virtual ranks inside one process, one thread each, exchanging
// messages through shared mailboxes. For tests and for benchmarks that isolate combine speed on
// one device. Sends complete at once (the bytes are copied into the mailbox).
#pragma once

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "composite/transport.hpp"

namespace vki::composite {

// The shared state of one group of virtual ranks.
class LocalFabric {
 public:
  explicit LocalFabric(int ranks) : ranks_(ranks) {}
  int ranks() const { return ranks_; }

 private:
  friend class LocalTransport;
  friend void run_local_ranks(int ranks, const std::function<void(Transport&)>& body);
  using Key = std::tuple<int, int, int>;  // (from, to, tag)
  int ranks_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<Key, std::vector<std::vector<std::byte>>> mailbox_;
  // all_gather: values of the current generation, and how many ranks have read them.
  std::vector<std::string> gathered_;
  int arrived_ = 0, departed_ = 0;
  // Set when a virtual rank failed: everyone still waiting gives up instead of hanging.
  bool aborted_ = false;
};

class LocalTransport : public Transport {
 public:
  LocalTransport(LocalFabric& fabric, int rank) : fabric_(fabric), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return fabric_.ranks(); }
  const char* name() const override { return "local"; }
  Request send(int peer, int tag, std::span<const std::byte> bytes) override;
  Request receive(int peer, int tag, std::span<std::byte> bytes) override;
  Completion wait_any(std::span<Request> requests) override;
  std::vector<std::string> all_gather(const std::string& value) override;

 private:
  // One entry per request handed out; sends are complete from the start.
  struct Pending {
    bool is_send;
    int peer, tag;
    std::span<std::byte> bytes;
  };
  LocalFabric& fabric_;
  int rank_;
  std::vector<Pending> pending_;
};

// Runs body(transport) on `ranks` virtual ranks in parallel threads and, after all have
// finished, rethrows the exception of the rank that failed first.
void run_local_ranks(int ranks, const std::function<void(Transport&)>& body);

}  // namespace vki::composite
