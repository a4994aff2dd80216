// How `vkinsitu render` emulates a simulation's domain decomposition when every rank reads the
// same input: each rank keeps its share of the particles, with their global input indices, so
// ID images stay global and colours do not depend on the split.
//   slab-x|y|z   equal-width slabs of the particles' bounding box along that axis;
//   interleaved  particle i goes to rank i mod P;
//   random       a fixed hash of the index picks the rank (reproducible);
//   none         every rank keeps what it read (per-rank input files).
// Invalid particles (NaN, bad radius) go to the rank their index would pick, so each is skipped
// and counted exactly once.
#pragma once

#include <string>

#include "io/particles.hpp"

namespace vki::composite {

enum class Partition { SlabX, SlabY, SlabZ, Interleaved, Random, None };

Partition parse_partition(const std::string& text);
const char* partition_name(Partition partition);

Particles take_share(const Particles& all, Partition partition, int rank, int ranks);

}  // namespace vki::composite
