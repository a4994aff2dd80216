#include "composite/mpi_transport.hpp"

#include <mpi.h>

#include <cstdlib>
#include <vector>

#include "util/error.hpp"
#include "util/mpi_check.hpp"

namespace vki::composite {
namespace {

class MpiTransport : public Transport {
 public:
  explicit MpiTransport(MPI_Comm comm) {
    check_mpi(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  ~MpiTransport() override { MPI_Comm_free(&comm_); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  const char* name() const override { return "host-mpi"; }

  Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    MPI_Request r;
    check_mpi(
        MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, peer, tag, comm_, &r),
        "MPI_Isend");
    return store(r);
  }
  Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    VKI_REQUIRE(bytes.size() <= size_t(INT32_MAX), Error,
                "host-mpi: a message of " << bytes.size() << " bytes exceeds MPI's int count");
    MPI_Request r;
    check_mpi(
        MPI_Irecv(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, peer, tag, comm_, &r),
        "MPI_Irecv");
    return store(r);
  }
  Completion wait_any(std::span<Request> requests) override {
    std::vector<MPI_Request> mpi(requests.size(), MPI_REQUEST_NULL);
    for (size_t i = 0; i < requests.size(); ++i)
      if (requests[i] != kNoRequest) mpi[i] = requests_.at(static_cast<size_t>(requests[i]));
    int index = MPI_UNDEFINED;
    MPI_Status status;
    check_mpi(MPI_Waitany(static_cast<int>(mpi.size()), mpi.data(), &index, &status),
              "MPI_Waitany");
    VKI_REQUIRE(index != MPI_UNDEFINED, Error, "host-mpi: wait_any with nothing pending");
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    requests_[static_cast<size_t>(requests[index])] = MPI_REQUEST_NULL;
    requests[index] = kNoRequest;
    // Handles are indices; once none is live, start over so long runs do not grow the table.
    bool live = false;
    for (MPI_Request r : requests_) live = live || r != MPI_REQUEST_NULL;
    if (!live) requests_.clear();
    return {static_cast<size_t>(index), static_cast<size_t>(count < 0 ? 0 : count)};
  }
  std::vector<std::string> all_gather(const std::string& value) override {
    int length = static_cast<int>(value.size());
    std::vector<int> lengths(size_), offsets(size_);
    check_mpi(MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, comm_),
              "MPI_Allgather");
    int total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = total;
      total += lengths[r];
    }
    std::string all(static_cast<size_t>(total), '\0');
    check_mpi(MPI_Allgatherv(value.data(), length, MPI_CHAR, all.data(), lengths.data(),
                             offsets.data(), MPI_CHAR, comm_),
              "MPI_Allgatherv");
    std::vector<std::string> values;
    for (int r = 0; r < size_; ++r) values.push_back(all.substr(offsets[r], lengths[r]));
    return values;
  }

 private:
  Request store(MPI_Request r) {
    requests_.push_back(r);
    return static_cast<Request>(requests_.size() - 1);
  }

  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  std::vector<MPI_Request> requests_;
};

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession() {
  int provided = 0;
  check_mpi(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::abort();
}

std::unique_ptr<Transport> make_mpi_transport(const void* mpi_comm) {
  return std::make_unique<MpiTransport>(mpi_comm ? *static_cast<const MPI_Comm*>(mpi_comm)
                                                 : MPI_COMM_WORLD);
}

}  // namespace vki::composite
