// The CUDA backend on several ranks under mpirun (all of them on this machine's one GPU): the
// slab exchange through the host (dem/cuda/slab_exchange.hpp) gives exactly the trajectories
// of the CUDA backend on one rank, in a settling bed and with the gas jets stirring, and
// migration keeps every particle exactly once; the CPU backend on one rank ends within 1e-10 of
// the settling run. Without a CUDA device every rank reports SKIPPED.
#include <cuda_runtime.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <vector>

#include "dem/cuda/cuda_simulation.hpp"
#include "dem/mpi_domain.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/agitated_lattice.hpp"
#include "tests/dem/mpi_support.hpp"

namespace vki::dem {
namespace {

bool cuda_present() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

DemConfig bed(bool gas) {
  DemConfig c;
  c.particle_count = 1200;
  c.box = {0.04, 0.016, 0.05};
  c.gas.bed_height = 0.03;
  if (!gas) c.gas.drag_rate = 0.0;
  return c;
}

// Steps the scene on every rank's slab and on one rank (each rank steps its own copy) and
// checks the split run against the one-rank one: the particle count after every step,
// migrations happened, and (zero tolerance, as DemMpi.ThreeRanksMatchOneRankExactly argues)
// the final states. Returns the split run's final state.
ParticleState expect_same_as_one_rank(const DemConfig& c, const std::vector<InitialParticle>& start,
                                      int steps) {
  SingleRankDomain alone;
  CudaSimulation reference(c, alone, start);
  MpiDomain domain(MPI_COMM_WORLD);
  CudaSimulation split(c, domain, start);
  uint64_t wrong_steps = 0;
  for (int s = 0; s < steps; ++s) {
    reference.step();
    split.step();
    if (split.global_count() != c.particle_count) ++wrong_steps;
  }
  EXPECT_EQ(wrong_steps, 0u);
  EXPECT_GT(domain.sum(split.migrated_count()), 20u) << "too few migrations to test anything";
  const ParticleState state = split.download();
  const Departure d = departure_from(state, reference.download(), start);
  EXPECT_EQ(d.max_difference, 0.0);
  EXPECT_GT(d.moved, c.radius) << "nothing moved: the comparison would be empty";
  return state;
}

TEST(DemMpiCuda, SettlingOnSeveralRanksIsOneRankExactly) {
  if (!cuda_present()) GTEST_SKIP() << "no CUDA device (GPU test skipped)";
  if (world_size() < 2) GTEST_SKIP() << "needs 2 or more ranks";
  const DemConfig c = bed(false);
  const std::vector<InitialParticle> start = agitated_lattice(c, 0.3, 99);
  const int steps = 1000;
  const ParticleState split = expect_same_as_one_rank(c, start, steps);
  // The CPU backend: equal bits for 200 steps (DemCuda.MatchesCpuBitForBitWithoutGas); over
  // 1000 steps of this bed an H100 ended 8e-13 apart, so some operation rounds differently now
  // and then, and contacts amplify it. The bound (m for positions, m/s for velocities) is
  // 1e-7 r, far below anything a frame shows.
  SingleRankDomain alone;
  Simulation cpu(c, alone, 1, start);
  cpu.advance(steps);
  const Departure d = departure_from(split, cpu.state(), start);
  std::printf("[ measure  ] %d steps: max difference from the CPU backend %.3g\n", steps,
              d.max_difference);
  EXPECT_LT(d.max_difference, 1e-10);
}

TEST(DemMpiCuda, JetsOnSeveralRanksAreOneRankExactly) {
  if (!cuda_present()) GTEST_SKIP() << "no CUDA device (GPU test skipped)";
  if (world_size() < 2) GTEST_SKIP() << "needs 2 or more ranks";
  const DemConfig c = bed(true);  // the jets stir: particles cross slabs both ways
  expect_same_as_one_rank(c, agitated_lattice(c, 0.2, 99), 800);
}

}  // namespace
}  // namespace vki::dem

int main(int argc, char** argv) { return vki::dem::run_mpi_tests(argc, argv); }
