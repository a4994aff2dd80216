#include "cuda_interop/cuda_ipc_transport.hpp"

#include <unistd.h>

#include <memory>
#include <vector>

#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/device_transport.hpp"

namespace vki::cuda {
namespace {

using composite::Completion;
using composite::kNoRequest;
using composite::Request;

// A receiver's offer: where the sender may copy, and how much room there is.
struct Offer {
  cudaIpcMemHandle_t handle{};
  uint64_t capacity = 0;
};

// One send or receive and the control messages it waits on. Sends: control[0] receives the
// offer; then the copy; then control[1] sends the byte count. Receives: control[0] sends the
// offer, control[1] receives the byte count. Heap-allocated: control messages point into it.
struct Operation {
  bool is_send = false;
  int peer = 0;
  int tag = 0;
  std::byte* data = nullptr;
  uint64_t bytes = 0;  // send: the message; receive: capacity, then what arrived
  Offer offer;
  uint64_t reply = 0;  // the byte count the sender reports
  Request control[2] = {kNoRequest, kNoRequest};
  bool returned = false;  // reported complete by wait_any
  bool complete() const { return control[0] == kNoRequest && control[1] == kNoRequest; }
};

// Offers and replies of message `tag` get control tags of their own, so a pair of ranks that
// exchange both ways in one round never mistakes one for the other.
int offer_tag(int tag) { return 2 * tag; }
int reply_tag(int tag) { return 2 * tag + 1; }

std::span<std::byte> bytes_of(auto& value) { return std::as_writable_bytes(std::span(&value, 1)); }

class CudaIpcTransport : public DeviceTransport {
 public:
  CudaIpcTransport(composite::Transport& control, bool one_gpu)
      : DeviceTransport(control), one_gpu_(one_gpu) {
    cudaStream_t stream = nullptr;
    VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    stream_ = stream;
  }
  ~CudaIpcTransport() override { cudaStreamDestroy(stream_); }
  const char* name() const override { return "cuda-ipc"; }
  bool latency_bound() const override { return one_gpu_; }

  Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    Operation& op = add(true, peer, tag, const_cast<std::byte*>(bytes.data()), bytes.size());
    op.control[0] = control_.receive(peer, offer_tag(tag), bytes_of(op.offer));
    return static_cast<Request>(operations_.size() - 1);
  }

  Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    Operation& op = add(false, peer, tag, bytes.data(), bytes.size());
    op.offer.capacity = bytes.size();
    if (!bytes.empty()) VKI_CUDA_CHECK(cudaIpcGetMemHandle(&op.offer.handle, bytes.data()));
    op.control[0] = control_.send(peer, offer_tag(tag), bytes_of(op.offer));
    op.control[1] = control_.receive(peer, reply_tag(tag), bytes_of(op.reply));
    return static_cast<Request>(operations_.size() - 1);
  }

  Completion wait_any(std::span<Request> requests) override {
    return wait_for_any(
        operations_, requests, [](const Operation& op) { return op.complete(); },
        [](const Operation& op) { return op.reply; }, [this] { progress(); });
  }

 private:
  Operation& add(bool is_send, int peer, int tag, std::byte* data, uint64_t bytes) {
    auto op = std::make_unique<Operation>();
    op->is_send = is_send;
    op->peer = peer;
    op->tag = tag;
    op->data = data;
    op->bytes = bytes;
    operations_.push_back(std::move(op));
    return *operations_.back();
  }

  // Waits for one control message of any operation and moves that operation on.
  void progress() {
    std::vector<Request> pending;
    std::vector<std::pair<Operation*, int>> owners;
    for (auto& op : operations_)
      for (int slot = 0; slot < 2; ++slot)
        if (op->control[slot] != kNoRequest) {
          pending.push_back(op->control[slot]);
          owners.emplace_back(op.get(), slot);
        }
    VKI_REQUIRE(!pending.empty(), Error, "cuda-ipc: wait_any with nothing pending");
    Completion done = control_.wait_any(pending);
    auto [op, slot] = owners[done.index];
    op->control[slot] = kNoRequest;
    if (op->is_send && slot == 0) deliver(*op);
    if (!op->is_send && slot == 1)
      VKI_REQUIRE(op->reply <= op->bytes, Error,
                  "cuda-ipc: rank " << op->peer << " reports " << op->reply
                                    << " bytes for a receive of at most " << op->bytes);
  }

  // The offer of a send's peer arrived: copy the message into the peer's buffer, then reply.
  void deliver(Operation& op) {
    VKI_REQUIRE(op.bytes <= op.offer.capacity, Error,
                "cuda-ipc: a message of " << op.bytes << " bytes for rank " << op.peer
                                          << ", which offers room for " << op.offer.capacity);
    if (op.bytes > 0) {
      void* peer_buffer = nullptr;
      VKI_CUDA_CHECK(
          cudaIpcOpenMemHandle(&peer_buffer, op.offer.handle, cudaIpcMemLazyEnablePeerAccess));
      cudaError_t copied =
          cudaMemcpyAsync(peer_buffer, op.data, op.bytes, cudaMemcpyDefault, stream_);
      if (copied == cudaSuccess) copied = cudaStreamSynchronize(stream_);
      // Closed before the reply: the receiver may free its buffer as soon as it has the reply.
      cudaError_t closed = cudaIpcCloseMemHandle(peer_buffer);
      VKI_CUDA_CHECK(copied);
      VKI_CUDA_CHECK(closed);
    }
    op.reply = op.bytes;
    op.control[1] = control_.send(op.peer, reply_tag(op.tag), bytes_of(op.reply));
  }

  cudaStream_t stream_ = nullptr;
  bool one_gpu_ = false;
  std::vector<std::unique_ptr<Operation>> operations_;
};

}  // namespace

std::unique_ptr<composite::Transport> make_cuda_ipc_transport(composite::Transport& control,
                                                              bool one_gpu) {
  return std::make_unique<CudaIpcTransport>(control, one_gpu);
}

std::string ranks_on_several_nodes(composite::Transport& control) {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::vector<std::string> hosts = control.all_gather(host);
  for (const std::string& other : hosts)
    if (other != hosts.front())
      return "the ranks run on several nodes (" + hosts.front() + ", " + other +
             "), and CUDA IPC reaches the GPUs of one node only";
  return "";
}

}  // namespace vki::cuda
