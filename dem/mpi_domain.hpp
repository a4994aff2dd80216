// The Domain over MPI: slab neighbours are ranks r - 1 and r + 1 of a duplicate of the given
// communicator (so the simulation's messages never meet the application's). The only DEM file
// that includes MPI; built with VKINSITU_MPI.
#pragma once

#include <mpi.h>

#include "dem/domain.hpp"

namespace vki::dem {

class MpiDomain final : public Domain {
 public:
  explicit MpiDomain(MPI_Comm comm);
  ~MpiDomain() override;
  MpiDomain(const MpiDomain&) = delete;
  MpiDomain& operator=(const MpiDomain&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<double> exchange_with_neighbours(const std::vector<double>& to_lower,
                                               const std::vector<double>& to_upper) override;
  double sum(double value) override;
  uint64_t sum(uint64_t value) override;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
};

}  // namespace vki::dem
