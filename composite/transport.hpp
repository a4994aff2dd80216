// The messaging the compositing executor needs, as a table of operations (IceT's communicator):
// non-blocking point-to-point sends and receives, waiting for any of them, and one collective
// (all_gather) that ranks use to agree on success and configuration before any exchange.
// Implementations: `local` (virtual ranks in one process, local_transport.hpp) and `host-mpi`
// (mpi_transport.hpp); the GPU transports (cuda_interop/gpu_transports.hpp) carry device memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "util/error.hpp"

namespace vki::composite {

// Where the bytes of a transport's messages live. A Device transport (cuda-ipc, nccl,
// cuda-aware-mpi) takes and fills device pointers, so the executor asks the combine backend for
// its device messages (KeyImage::device_messages) instead of encoding on the host.
enum class MessageMemory { Host, Device };

using Request = int64_t;  // transport-defined handle; kNoRequest once completed
constexpr Request kNoRequest = -1;

struct Completion {
  size_t index;  // which request of the span passed to wait_any
  size_t bytes;  // bytes received (0 for sends)
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual const char* name() const = 0;
  virtual MessageMemory memory() const { return MessageMemory::Host; }
  // Whether a message's fixed cost outweighs its bytes by far (every rank on one GPU, where
  // bytes move at memory speed): Strategy::Auto then takes the schedule of fewest messages.
  virtual bool latency_bound() const { return false; }

  // `bytes` must stay valid until the request completes. A receive's span is its capacity; the
  // message may be shorter (Completion::bytes), never longer.
  virtual Request send(int peer, int tag, std::span<const std::byte> bytes) = 0;
  virtual Request receive(int peer, int tag, std::span<std::byte> bytes) = 0;
  // Blocks until one of the not-yet-completed requests completes, marks it kNoRequest and
  // reports it. At least one request must be pending.
  virtual Completion wait_any(std::span<Request> requests) = 0;

  // Collective: every rank contributes `value`; returns all ranks' values in rank order.
  virtual std::vector<std::string> all_gather(const std::string& value) = 0;
};

// The error every rank throws after agreeing that a step failed somewhere: ranks that catch it
// can end normally, since none of them is left waiting.
class CollectiveError : public UsageError {
 public:
  using UsageError::UsageError;
};

// Collective error agreement (DESIGN.md, "Errors are collective"): every rank reports whether
// its step succeeded; if any failed, every rank throws the same CollectiveError naming the failing
// ranks and their messages. Call it before anything that would otherwise wait on a failed rank.
void agree(Transport& transport, const std::string& step, const std::string& error_or_empty);

// Runs `step` and agrees on its success with every rank (any exception counts as failure).
template <class Step>
void collectively(Transport& transport, const std::string& name, Step&& step) {
  std::string error;
  try {
    step();
  } catch (const std::exception& e) {
    error = e.what();
  }
  agree(transport, name, error);
}

// Every rank must pass the same `description` (image size, strategy, codec, ...); otherwise every
// rank throws a CollectiveError listing what each rank had.
void agree_same(Transport& transport, const std::string& what, const std::string& description);

}  // namespace vki::composite
