// What every GPU transport shares: messages in device memory, and rank, size and the collective
// all_gather taken from the host transport its control messages use.
#pragma once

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

}  // namespace vki::cuda
