// The CUDA backend on several ranks under mpirun (all of them on this machine's one GPU): the
// slab exchange through the host (dem/cuda/slab_exchange.hpp) gives exactly the trajectories
// of the CUDA backend on one rank, in a settling bed and with the gas jets stirring, and
// migration keeps every particle exactly once; without gas the CPU backend on one rank agrees
// exactly as well; each cell lists its particles by id whatever migration did to their order;
// and a rank that starts empty fills up (its arrays grow from nothing). Without a CUDA device
// every rank reports SKIPPED.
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
// checks the split run against the one-rank one: the particle count after every step, the
// cell lists in id order every 10th, migrations happened, and (zero tolerance, as
// DemMpi.ThreeRanksMatchOneRankExactly argues) the final states. Returns the split run's final
// state.
ParticleState expect_same_as_one_rank(const DemConfig& c, const std::vector<InitialParticle>& start,
                                      int steps) {
  SingleRankDomain alone;
  CudaSimulation reference(c, alone, start);
  MpiDomain domain(MPI_COMM_WORLD);
  CudaSimulation split(c, domain, start);
  uint64_t wrong_steps = 0, unordered = 0;
  for (int s = 0; s < steps; ++s) {
    reference.step();
    split.step();
    if (split.global_count() != start.size()) ++wrong_steps;
    if (s % 10 == 0) unordered += split.cell_entries_out_of_id_order();
  }
  EXPECT_EQ(wrong_steps, 0u);
  // Within a cell contacts are summed in list order: any other order than the CPU's changes
  // the last bits of a force, which a few steps of contacts may not yet show.
  EXPECT_EQ(domain.sum(uint64_t{unordered}), 0u);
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
  // Without gas the CUDA backend is the CPU's bit for bit (DemCuda.MatchesCpuBitForBitWithoutGas),
  // so the CPU on one rank must agree exactly too. An H100 once measured 8e-13 here: the sort
  // then ignored the id bits of its keys, so cells of several particles listed them out of id
  // order after migration (the check above now sees that directly).
  SingleRankDomain alone;
  Simulation cpu(c, alone, 1, start);
  cpu.advance(steps);
  const Departure d = departure_from(split, cpu.state(), start);
  std::printf("[ measure  ] %d steps: max difference from the CPU backend %.3g\n", steps,
              d.max_difference);
  EXPECT_EQ(d.max_difference, 0.0);
}

// The outer thirds of the bed thrown at each other: the middle rank starts with no particle
// (its arrays hold none), then takes ghosts and arrivals from both sides, growing past any room
// it had; they collide in its slab.
TEST(DemMpiCuda, AnEmptyRankFillsUp) {
  if (!cuda_present()) GTEST_SKIP() << "no CUDA device (GPU test skipped)";
  if (world_size() != 3) GTEST_SKIP() << "needs 3 ranks";
  DemConfig c = bed(false);
  std::vector<InitialParticle> start;
  for (InitialParticle q : agitated_lattice(c, 0.1, 7)) {
    if (q.x > 0.3 * c.box[0] && q.x < 0.7 * c.box[0]) continue;
    q.vx += q.x < 0.5 * c.box[0] ? 0.5 : -0.5;  // m/s: 10 mm in 600 steps
    start.push_back(q);
  }
  c.particle_count = static_cast<uint32_t>(start.size());
  expect_same_as_one_rank(c, start, 600);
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
