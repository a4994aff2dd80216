// A transport under a placement (topology.hpp): the schedule's rank l runs on the process of
// rank placement[l] of the transport underneath. Every strategy sees logical ranks; messages and
// the all_gather are mapped to physical ones. The composite does not change (min does not care
// who combines what), only which links carry which round.
#pragma once

#include <vector>

#include "composite/transport.hpp"

namespace vki::composite {

class PlacedTransport : public Transport {
 public:
  // Throws UsageError unless `placement` is a permutation of the inner transport's ranks.
  PlacedTransport(Transport& inner, std::vector<int> placement);
  int rank() const override { return logical_[static_cast<size_t>(inner_.rank())]; }
  int size() const override { return inner_.size(); }
  const char* name() const override { return inner_.name(); }
  MessageMemory memory() const override { return inner_.memory(); }
  bool latency_bound() const override { return inner_.latency_bound(); }
  Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    return inner_.send(placement_.at(static_cast<size_t>(peer)), tag, bytes);
  }
  Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    return inner_.receive(placement_.at(static_cast<size_t>(peer)), tag, bytes);
  }
  Completion wait_any(std::span<Request> requests) override { return inner_.wait_any(requests); }
  std::vector<std::string> all_gather(const std::string& value) override;

 private:
  Transport& inner_;
  std::vector<int> placement_;  // logical rank -> inner rank
  std::vector<int> logical_;    // inner rank -> logical rank
};

}  // namespace vki::composite
