// A stand-in simulation for the interop tests: a CUDA kernel that writes step `step` of a
// deterministic particle set (float x, y, z, radius per particle) into device memory. The
// host computes the same values with expected_sphere(), so a frame can be checked against
// exactly one step.
#pragma once

#include <cstdint>

struct CUstream_st;

namespace vki::test {

struct Float4 {
  float x, y, z, w;
};

// Particles on a grid of side `side` in x/y, pushed along z by the step (so every step renders
// a different image), radius 0.3.
Float4 expected_sphere(uint64_t index, uint64_t step, uint64_t side);

// Slow enough on purpose (many dependent passes over each particle) that a missing wait
// would let the render see a half-written step.
void write_step(Float4* positions, uint64_t count, uint64_t step, uint64_t side,
                CUstream_st* stream);

}  // namespace vki::test
