// The CUDA combine kernels, behind plain launchers (no CUDA types, C++17) so that nvcc compiles
// them apart from the C++20 code that calls them. Each reproduces composite/codec.cpp bit for
// bit: exact min, the sparse run scatter, the compact word <-> key mapping (same depth lattice,
// same correctly rounded double operations, no FMA contraction), and the finite depth range.
// Launches are asynchronous on `stream`; pointers are device pointers.
#pragma once

#include <cstdint>

struct CUstream_st;

namespace vki::cuda::kernels {

using Stream = CUstream_st*;

// codec.cpp's DepthLattice as plain data.
struct Lattice {
  double lo = 0, scale = 0, step = 0;
};
Lattice make_lattice(float lo, float hi);

// dst[i] = min(dst[i], src[i]).
void min_exact(uint64_t* dst, const uint64_t* src, uint64_t count, Stream stream);

// Compact words to keys, min-combined into or copied over dst. The first reserved word found (if
// any) is stored at *bad_word, which the caller zeroes first (a reserved word is never 0).
void decode_compact(uint64_t* dst, const uint32_t* words, uint64_t count, const Lattice& lattice,
                    bool combine, uint32_t* bad_word, Stream stream);
// Keys to compact words (the sender's side of a GPU transport).
void encode_compact(uint32_t* words, const uint64_t* keys, uint64_t count, const Lattice& lattice,
                    Stream stream);
// Projects keys onto the compact lattice in place (PixelCodec::quantize).
void quantize_compact(uint64_t* keys, uint64_t count, const Lattice& lattice, Stream stream);

// Sparse runs, already validated by the host: run r has `covered` keys starting at word
// source[r] of `message` that land at pixel pixel[r]; first_key[r] is the exclusive prefix sum
// of covered counts (first_key[runs] = total). Copy mode callers fill background first.
void scatter_sparse(uint64_t* dst, const uint64_t* message, const uint64_t* first_key,
                    const uint64_t* pixel, const uint64_t* source, uint32_t runs,
                    uint64_t total_keys, bool combine, Stream stream);

// Min and max finite depth of `keys` into range[0], range[1] as order-preserving uint32 codes
// (decode with depth_of_code); range must hold {UINT32_MAX, 0} before the call.
void depth_range(const uint64_t* keys, uint64_t count, uint32_t* range, Stream stream);
float depth_of_code(uint32_t code);

}  // namespace vki::cuda::kernels
