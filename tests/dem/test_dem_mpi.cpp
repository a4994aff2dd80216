// The slab decomposition under mpirun: migration conserves the particle set while a bed
// settles (1-4 ranks), and 3 ranks follow exactly the trajectories of 1 rank. Every verdict is
// reduced over the ranks before it is asserted, so all ranks pass or fail together.
#include <gtest/gtest.h>
#include <mpi.h>

#include <vector>

#include "dem/mpi_domain.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/agitated_lattice.hpp"
#include "tests/dem/mpi_support.hpp"

namespace vki::dem {
namespace {

DemConfig bed(uint32_t particles) {
  DemConfig c;
  c.particle_count = particles;
  c.box = {0.04, 0.016, 0.05};
  c.gas.bed_height = 0.03;
  return c;
}

TEST(DemMpi, MigrationConservesParticlesWhileSettling) {
  DemConfig settling = bed(1200);
  settling.gas.drag_rate = 0.0;
  MpiDomain domain(MPI_COMM_WORLD);
  Simulation sim(settling, domain, 1, agitated_lattice(settling, 0.3, 99));
  uint64_t wrong_steps = 0;
  for (int s = 0; s < 1500; ++s) {
    sim.step();
    if (sim.global_count() != settling.particle_count) ++wrong_steps;
  }
  EXPECT_EQ(wrong_steps, 0u);
  const uint64_t migrated = domain.sum(sim.migrated_count());
  if (world_size() > 1) {
    EXPECT_GT(migrated, 100u) << "too few migrations to test anything";
  }
  // Every id exactly once: ids fill 0..N-1 after sorting.
  const std::vector<double> all = gather_by_id(sim.state());
  double missing = 0.0;
  if (world_rank() == 0) {
    missing = std::abs(static_cast<double>(all.size() / kRecord) - settling.particle_count);
    for (std::size_t k = 0; k < all.size() / kRecord; ++k) {
      if (all[k * kRecord] != static_cast<double>(k)) ++missing;
    }
  }
  EXPECT_EQ(broadcast(missing), 0.0);
  // Owned particles lie in this rank's slab after a step's migration.
  sim.step();
  uint64_t outside = 0;
  for (std::size_t i = 0; i < sim.local_count(); ++i) {
    const double x = sim.state().x[i];
    outside += x < sim.slab().lo - sim.parameters().cell_size ||
               x >= sim.slab().hi + sim.parameters().cell_size;
  }
  EXPECT_EQ(domain.sum(outside), 0u);
}

// Forces are summed per particle in an order fixed by the global cell grid and the partners'
// ids (dem/cell_list.hpp), and ghosts are exact copies, so no floating-point sum is reordered
// between 1 and 3 ranks: the tolerance is zero. A missed ghost or a spring history lost in
// migration would show as differences of the order of a contact's overlap (1e-5 m), far above.
TEST(DemMpi, ThreeRanksMatchOneRankExactly) {
  if (world_size() != 3) GTEST_SKIP() << "needs 3 ranks";
  const DemConfig c = bed(1200);  // gas on: jets stir, particles cross slabs
  const std::vector<InitialParticle> start = agitated_lattice(c, 0.2, 99);
  const int steps = 800;
  SingleRankDomain alone;
  Simulation reference(c, alone, 1, start);
  MpiDomain domain(MPI_COMM_WORLD);
  Simulation split(c, domain, 1, start);
  for (int s = 0; s < steps; ++s) {
    reference.step();
    split.step();
  }
  EXPECT_GT(domain.sum(split.migrated_count()), 20u);
  const Departure d = departure_from(split.state(), reference.state(), start);
  EXPECT_EQ(d.max_difference, 0.0);
  EXPECT_GT(d.moved, c.radius) << "nothing moved: the comparison would be empty";
}

}  // namespace
}  // namespace vki::dem

int main(int argc, char** argv) { return vki::dem::run_mpi_tests(argc, argv); }
