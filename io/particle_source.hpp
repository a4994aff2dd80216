// One entry point from a command-line particle spec to particles. A spec is one of
//   random:N  or  random:N:SEED   random_particles(N, SEED), SEED 1 by default, 0 <= N < 2^31
//   lattice:NX,NY,NZ              lattice_particles, each at least 1, product < 2^31
//   sample                        sample_particles(), the built-in demo scene
//   PATH                          a file, by extension: .npy, .csv, .dump or .lammpstrj
//                                 (any case), or a LAMMPS dump by content: a file whose first
//                                 line is "ITEM: TIMESTEP"
// Generator specs win over files of the same name. Integers are parsed strictly: "random:10x",
// "random:-5" and "random:1e3" are errors.
#pragma once

#include <string>

#include "io/particles.hpp"

namespace vki {

// scalar_column picks the scalar column of CSV and LAMMPS files; for specs without named columns
// (generators, .npy) a non-empty one is an error rather than silently ignored. Particles.source
// is the spec. Throws UsageError naming the spec for a bad spec, a missing file or an unknown
// file type, and whatever UsageError the reader throws for a bad file.
Particles load_particles(const std::string& spec, const std::string& scalar_column = "");

}  // namespace vki
