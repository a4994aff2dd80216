#include "dem/mpi_domain.hpp"

#include <climits>
#include <string>

#include "util/error.hpp"
#include "util/mpi_check.hpp"

namespace vki::dem {
namespace {

int message_count(const std::vector<double>& message) {
  VKI_REQUIRE(message.size() <= static_cast<std::size_t>(INT_MAX), Error,
              "dem: a message of " << message.size() << " values exceeds MPI's int count");
  return static_cast<int>(message.size());
}

constexpr int kCountTag = 71, kDataTag = 72;

}  // namespace

MpiDomain::MpiDomain(MPI_Comm comm) {
  check_mpi(MPI_Comm_dup(comm, &comm_), "dem: MPI_Comm_dup");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

MpiDomain::~MpiDomain() { MPI_Comm_free(&comm_); }

std::vector<double> MpiDomain::exchange_with_neighbours(const std::vector<double>& to_lower,
                                                        const std::vector<double>& to_upper) {
  const int lower = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
  const int upper = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
  // Sizes first, so each side can allocate exactly what arrives.
  int send_counts[2] = {message_count(to_lower), message_count(to_upper)};
  int receive_counts[2] = {0, 0};
  MPI_Request requests[4];
  check_mpi(MPI_Irecv(&receive_counts[0], 1, MPI_INT, lower, kCountTag, comm_, &requests[0]),
            "dem: MPI_Irecv");
  check_mpi(MPI_Irecv(&receive_counts[1], 1, MPI_INT, upper, kCountTag, comm_, &requests[1]),
            "dem: MPI_Irecv");
  check_mpi(MPI_Isend(&send_counts[0], 1, MPI_INT, lower, kCountTag, comm_, &requests[2]),
            "dem: MPI_Isend");
  check_mpi(MPI_Isend(&send_counts[1], 1, MPI_INT, upper, kCountTag, comm_, &requests[3]),
            "dem: MPI_Isend");
  check_mpi(MPI_Waitall(4, requests, MPI_STATUSES_IGNORE), "dem: MPI_Waitall");

  std::vector<double> received(static_cast<std::size_t>(receive_counts[0]) + receive_counts[1]);
  check_mpi(MPI_Irecv(received.data(), receive_counts[0], MPI_DOUBLE, lower, kDataTag, comm_,
                      &requests[0]),
            "dem: MPI_Irecv");
  check_mpi(MPI_Irecv(received.data() + receive_counts[0], receive_counts[1], MPI_DOUBLE, upper,
                      kDataTag, comm_, &requests[1]),
            "dem: MPI_Irecv");
  check_mpi(
      MPI_Isend(to_lower.data(), send_counts[0], MPI_DOUBLE, lower, kDataTag, comm_, &requests[2]),
      "dem: MPI_Isend");
  check_mpi(
      MPI_Isend(to_upper.data(), send_counts[1], MPI_DOUBLE, upper, kDataTag, comm_, &requests[3]),
      "dem: MPI_Isend");
  check_mpi(MPI_Waitall(4, requests, MPI_STATUSES_IGNORE), "dem: MPI_Waitall");
  return received;
}

double MpiDomain::sum(double value) {
  double total = 0.0;
  check_mpi(MPI_Allreduce(&value, &total, 1, MPI_DOUBLE, MPI_SUM, comm_), "dem: MPI_Allreduce");
  return total;
}

uint64_t MpiDomain::sum(uint64_t value) {
  uint64_t total = 0;
  check_mpi(MPI_Allreduce(&value, &total, 1, MPI_UINT64_T, MPI_SUM, comm_), "dem: MPI_Allreduce");
  return total;
}

}  // namespace vki::dem
