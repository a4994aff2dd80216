// What every GPU transport shares: messages in device memory, and rank, size and the collective
// all_gather taken from the host transport its control messages use.
#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include "composite/transport.hpp"

namespace vki::cuda {

class DeviceTransport : public composite::Transport {
 public:
  explicit DeviceTransport(composite::Transport& control) : control_(control) {}
  int rank() const override { return control_.rank(); }
  int size() const override { return control_.size(); }
  composite::MessageMemory memory() const override { return composite::MessageMemory::Device; }
  std::vector<std::string> all_gather(const std::string& value) override {
    return control_.all_gather(value);
  }

 protected:
  composite::Transport& control_;
};

// wait_any over a GPU transport's operations, whose request numbers are indices into
// `operations`: returns the first of `requests` that is finished(op), calling progress() until
// one is; once every operation has been reported the list starts over. An operation has
// `is_send` and `returned`; received(op) is what a receive got.
template <class Operation, class Finished, class Received, class Progress>
composite::Completion wait_for_any(std::vector<std::unique_ptr<Operation>>& operations,
                                   std::span<composite::Request> requests, Finished finished,
                                   Received received, Progress progress) {
  for (;;) {
    for (size_t i = 0; i < requests.size(); ++i) {
      if (requests[i] == composite::kNoRequest) continue;
      Operation& op = *operations.at(static_cast<size_t>(requests[i]));
      if (!finished(op)) continue;
      requests[i] = composite::kNoRequest;
      op.returned = true;
      composite::Completion done{i, op.is_send ? 0 : received(op)};
      if (std::all_of(operations.begin(), operations.end(),
                      [](const std::unique_ptr<Operation>& o) { return o->returned; }))
        operations.clear();
      return done;
    }
    progress();
  }
}

}  // namespace vki::cuda
