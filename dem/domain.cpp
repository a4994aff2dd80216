#include "dem/domain.hpp"

#include <limits>

namespace vki::dem {

Slab slab_of(int rank, int ranks, double box_x) {
  const double infinity = std::numeric_limits<double>::infinity();
  return {rank == 0 ? -infinity : box_x * rank / ranks,
          rank == ranks - 1 ? infinity : box_x * (rank + 1) / ranks};
}

}  // namespace vki::dem
