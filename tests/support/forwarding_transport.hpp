// A transport that passes every operation to another, for tests that change one property of a
// transport (where its messages live, whether it is latency-bound) and keep its messaging.
#pragma once

#include "composite/transport.hpp"

namespace vki::test {

class ForwardingTransport : public composite::Transport {
 public:
  explicit ForwardingTransport(composite::Transport& inner) : inner_(inner) {}
  int rank() const override { return inner_.rank(); }
  int size() const override { return inner_.size(); }
  const char* name() const override { return inner_.name(); }
  composite::MessageMemory memory() const override { return inner_.memory(); }
  bool latency_bound() const override { return inner_.latency_bound(); }
  composite::Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    return inner_.send(peer, tag, bytes);
  }
  composite::Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    return inner_.receive(peer, tag, bytes);
  }
  composite::Completion wait_any(std::span<composite::Request> requests) override {
    return inner_.wait_any(requests);
  }
  std::vector<std::string> all_gather(const std::string& value) override {
    return inner_.all_gather(value);
  }

 private:
  composite::Transport& inner_;
};

}  // namespace vki::test
