// The decomposition of the box into slabs along x, one per rank, and the few collective
// operations the simulation needs from the ranks, behind an interface so the core builds and
// runs without MPI: SingleRankDomain here, MpiDomain (dem/mpi_domain.hpp) over an MPI_Comm.
// What to send (halos, migrants) is decided in dem/halo.cpp, the same for every implementation.
#pragma once

#include <cstdint>
#include <vector>

namespace vki::dem {

// The x range a rank owns, [lo, hi); the outer ranks own everything beyond the walls too.
struct Slab {
  double lo, hi;
};
Slab slab_of(int rank, int ranks, double box_x);

class Domain {
 public:
  virtual ~Domain() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Sends to_lower to rank - 1 and to_upper to rank + 1 (nothing past either end) and returns
  // what those neighbours sent here, the lower neighbour's message first. Collective.
  virtual std::vector<double> exchange_with_neighbours(const std::vector<double>& to_lower,
                                                       const std::vector<double>& to_upper) = 0;
  virtual double sum(double value) = 0;      // over all ranks; collective
  virtual uint64_t sum(uint64_t value) = 0;  // over all ranks; collective
};

class SingleRankDomain final : public Domain {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<double> exchange_with_neighbours(const std::vector<double>&,
                                               const std::vector<double>&) override {
    return {};
  }
  double sum(double value) override { return value; }
  uint64_t sum(uint64_t value) override { return value; }
};

}  // namespace vki::dem
