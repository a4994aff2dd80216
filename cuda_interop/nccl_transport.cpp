#include "cuda_interop/nccl_transport.hpp"

#include <nccl.h>

#include <cstring>
#include <sstream>
#include <vector>

#include "cuda_interop/cuda_check.hpp"
#include "cuda_interop/device_transport.hpp"
#include "cuda_interop/rank_gpus.hpp"

namespace vki::cuda {
namespace {

using composite::Completion;
using composite::kNoRequest;
using composite::Request;

void check_nccl(ncclResult_t result, const char* what) {
  if (result == ncclSuccess) return;
  throw Error(std::string(what) + ": " + ncclGetErrorString(result));
}
#define VKI_NCCL_CHECK(call) check_nccl((call), #call)

struct Operation {
  bool is_send = false;
  int peer = 0;
  std::byte* data = nullptr;
  uint64_t capacity = 0;  // receives: the most that may arrive
  uint64_t size = 0;      // the message's size: sent ahead, or received ahead
  Request control = kNoRequest;
  bool transferred = false, returned = false;
};

// Ranks that share a GPU are refused on every rank alike.
void require_one_rank_per_gpu(composite::Transport& control) {
  std::ostringstream shared;
  for (const auto& [uuid, ranks] : ranks_by_gpu(control)) {
    if (ranks.size() < 2) continue;
    shared << (shared.tellp() > 0 ? "; " : "") << "ranks";
    for (int r : ranks) shared << " " << r;
    shared << " share GPU " << uuid;
  }
  if (shared.tellp() > 0)
    throw composite::CollectiveError(
        "--transport nccl needs one GPU per rank (NCCL hangs when ranks share a device), but " +
        shared.str() + ": use --transport cuda-ipc for ranks on one GPU");
}

class NcclTransport : public DeviceTransport {
 public:
  explicit NcclTransport(composite::Transport& control) : DeviceTransport(control) {
    require_one_rank_per_gpu(control);
    ncclUniqueId id{};
    composite::collectively(control, "ncclGetUniqueId", [&] {
      if (control.rank() == 0) VKI_NCCL_CHECK(ncclGetUniqueId(&id));
    });
    std::string root_id = control.all_gather(std::string(id.internal, sizeof id.internal)).front();
    std::memcpy(id.internal, root_id.data(), sizeof id.internal);
    composite::collectively(control, "ncclCommInitRank", [&] {
      cudaStream_t stream = nullptr;
      VKI_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
      stream_ = stream;
      VKI_NCCL_CHECK(ncclCommInitRank(&comm_, control.size(), id, control.rank()));
    });
  }
  ~NcclTransport() override {
    if (comm_) ncclCommDestroy(comm_);
    if (stream_) cudaStreamDestroy(stream_);
  }
  const char* name() const override { return "nccl"; }

  Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    Operation& op = add(true, peer, const_cast<std::byte*>(bytes.data()), bytes.size());
    op.size = bytes.size();
    op.control = control_.send(peer, tag, size_bytes(op));
    return static_cast<Request>(operations_.size() - 1);
  }

  Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    Operation& op = add(false, peer, bytes.data(), bytes.size());
    op.control = control_.receive(peer, tag, size_bytes(op));
    return static_cast<Request>(operations_.size() - 1);
  }

  Completion wait_any(std::span<Request> requests) override {
    return wait_for_any(
        operations_, requests, [](const Operation& op) { return op.transferred; },
        [](const Operation& op) { return op.size; }, [this] { transfer_posted(); });
  }

 private:
  static std::span<std::byte> size_bytes(Operation& op) {
    return std::as_writable_bytes(std::span(&op.size, 1));
  }
  Operation& add(bool is_send, int peer, std::byte* data, uint64_t capacity) {
    auto op = std::make_unique<Operation>();
    op->is_send = is_send;
    op->peer = peer;
    op->data = data;
    op->capacity = capacity;
    operations_.push_back(std::move(op));
    return *operations_.back();
  }

  // Every posted operation not yet transferred, as one group once all their sizes are known.
  void transfer_posted() {
    std::vector<Operation*> posted;
    for (auto& op : operations_)
      if (!op->transferred) posted.push_back(op.get());
    VKI_REQUIRE(!posted.empty(), Error, "nccl: wait_any with nothing pending");
    for (;;) {
      std::vector<Request> pending;
      std::vector<Operation*> owners;
      for (Operation* op : posted)
        if (op->control != kNoRequest) {
          pending.push_back(op->control);
          owners.push_back(op);
        }
      if (pending.empty()) break;
      owners[control_.wait_any(pending).index]->control = kNoRequest;
    }
    VKI_NCCL_CHECK(ncclGroupStart());
    for (Operation* op : posted) {
      if (op->size == 0) continue;  // both sides know: no transfer
      if (op->is_send) {
        VKI_NCCL_CHECK(ncclSend(op->data, op->size, ncclChar, op->peer, comm_, stream_));
      } else {
        VKI_REQUIRE(op->size <= op->capacity, Error,
                    "nccl: rank " << op->peer << " sends " << op->size
                                  << " bytes to a receive of at most " << op->capacity);
        VKI_NCCL_CHECK(ncclRecv(op->data, op->size, ncclChar, op->peer, comm_, stream_));
      }
    }
    VKI_NCCL_CHECK(ncclGroupEnd());
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream_));
    for (Operation* op : posted) op->transferred = true;
  }

  ncclComm_t comm_ = nullptr;
  cudaStream_t stream_ = nullptr;
  std::vector<std::unique_ptr<Operation>> operations_;
};

}  // namespace

std::unique_ptr<composite::Transport> open_nccl_transport(composite::Transport& control) {
  return std::make_unique<NcclTransport>(control);
}

}  // namespace vki::cuda
