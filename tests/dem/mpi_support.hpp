// What the DEM tests under mpirun share: the world's rank and size, every rank's owned
// particles gathered on rank 0 by id and compared with one rank's, a broadcast of rank 0's
// verdict, and a main() whose result is the worst rank's, reported once (by rank 0).
#pragma once

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/initial_condition.hpp"
#include "dem/particle_state.hpp"

namespace vki::dem {

inline int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

inline int world_size() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Record per owned particle: id, position, velocity; all ranks' records on rank 0, by id.
inline constexpr int kRecord = 7;
inline std::vector<double> gather_by_id(const ParticleState& s) {
  std::vector<double> mine;
  for (std::size_t i = 0; i < s.local_count; ++i) {
    mine.insert(mine.end(),
                {static_cast<double>(s.id[i]), s.x[i], s.y[i], s.z[i], s.vx[i], s.vy[i], s.vz[i]});
  }
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(world_size()), offsets(world_size(), 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  for (int r = 1; r < world_size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(world_rank() == 0 ? offsets.back() + counts.back() : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, MPI_COMM_WORLD);
  std::vector<double> sorted(all.size());
  const std::size_t n = all.size() / kRecord;
  for (std::size_t k = 0; k < n; ++k) {
    const auto id = static_cast<std::size_t>(all[k * kRecord]);
    if (id < n) std::copy_n(&all[k * kRecord], kRecord, &sorted[id * kRecord]);
  }
  return sorted;  // a missing or duplicated id leaves a zero record behind
}

inline double broadcast(double value) {
  MPI_Bcast(&value, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return value;
}

// How far every rank's owned particles (split) are from one rank's state (reference) of the
// same scene started from `start`: the largest difference of an id, position or velocity
// component (infinite when particles are missing or extra), and the largest x distance a
// reference particle moved, so that a test can tell a comparison of a frozen bed. Collective;
// the same values on every rank.
struct Departure {
  double max_difference = 0.0, moved = 0.0;
};
inline Departure departure_from(const ParticleState& split, const ParticleState& r,
                                const std::vector<InitialParticle>& start) {
  const std::vector<double> all = gather_by_id(split);
  Departure d;
  if (world_rank() == 0) {
    if (all.size() != r.local_count * kRecord) d.max_difference = INFINITY;
    for (std::size_t i = 0; i < r.local_count && d.max_difference < INFINITY; ++i) {
      const double* q = &all[r.id[i] * kRecord];
      const double expected[kRecord] = {
          static_cast<double>(r.id[i]), r.x[i], r.y[i], r.z[i], r.vx[i], r.vy[i], r.vz[i]};
      for (int k = 0; k < kRecord; ++k) {
        d.max_difference = std::max(d.max_difference, std::abs(q[k] - expected[k]));
      }
      d.moved = std::max(d.moved, std::abs(r.x[i] - start[r.id[i]].x));
    }
  }
  return {broadcast(d.max_difference), broadcast(d.moved)};
}

inline int run_mpi_tests(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  testing::InitGoogleTest(&argc, argv);
  // One report, from rank 0; the verdicts are the same everywhere.
  if (world_rank() != 0) {
    delete testing::UnitTest::GetInstance()->listeners().Release(
        testing::UnitTest::GetInstance()->listeners().default_result_printer());
  }
  const int local = RUN_ALL_TESTS();
  int result = 0;
  MPI_Allreduce(&local, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return result;
}

}  // namespace vki::dem
