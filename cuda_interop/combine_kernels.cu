#include <cuda_runtime.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "cuda_interop/combine_kernels.hpp"

namespace vki::cuda::kernels {
namespace {

constexpr uint64_t kBackground = ~uint64_t{0};
constexpr uint32_t kTopLevel = 65534;
constexpr uint32_t kCompactBackground = 0xFFFFFFFFu;
constexpr int kThreads = 256;

void check_launch(const char* kernel) {
  cudaError_t result = cudaGetLastError();
  if (result != cudaSuccess)
    throw std::runtime_error(std::string("launch of ") + kernel + ": " +
                             cudaGetErrorString(result));
}

unsigned blocks_for(uint64_t items) {
  // Grid-stride loops below: enough blocks to fill any current GPU, never more than needed.
  const uint64_t wanted = (items + kThreads - 1) / kThreads;
  return static_cast<unsigned>(wanted < 65536 ? (wanted > 0 ? wanted : 1) : 65536);
}

__device__ uint64_t umin(uint64_t a, uint64_t b) { return a < b ? a : b; }

__global__ void min_exact_vec2(ulonglong2* dst, const ulonglong2* src, uint64_t pairs) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < pairs;
       i += uint64_t{gridDim.x} * blockDim.x) {
    ulonglong2 a = dst[i];
    const ulonglong2 b = src[i];
    a.x = umin(a.x, b.x);
    a.y = umin(a.y, b.y);
    dst[i] = a;
  }
}

__global__ void min_exact_scalar(uint64_t* dst, const uint64_t* src, uint64_t count) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x)
    dst[i] = umin(dst[i], src[i]);
}

// codec.cpp's DepthLattice::index, nominal and level, with every double operation explicitly
// correctly rounded (__dadd_rn, __dmul_rn) so that nvcc cannot fuse them into an FMA.
__device__ uint32_t lattice_index(const Lattice& l, float depth) {
  const double t = __dmul_rn(__dsub_rn(static_cast<double>(depth), l.lo), l.scale);
  if (!(t > 0)) return 0;
  if (t >= kTopLevel) return kTopLevel;
  return static_cast<uint32_t>(rint(t));
}
__device__ float lattice_level(const Lattice& l, uint32_t q) {
  for (;;) {
    const float depth =
        __double2float_rn(__dadd_rn(l.lo, __dmul_rn(static_cast<double>(q), l.step)));
    const uint32_t back = lattice_index(l, depth);
    if (back == q) return depth;
    q = back;
  }
}

__device__ uint32_t to_565(uint32_t rgba) {
  auto round_to = [](uint32_t c8, uint32_t top) { return (c8 * top + 127) / 255; };
  return round_to(rgba & 0xFF, 31) << 11 | round_to(rgba >> 8 & 0xFF, 63) << 5 |
         round_to(rgba >> 16 & 0xFF, 31);
}
__device__ uint32_t from_565(uint32_t rgb) {
  const uint32_t r5 = rgb >> 11 & 31, g6 = rgb >> 5 & 63, b5 = rgb & 31;
  const uint32_t r8 = r5 << 3 | r5 >> 2, g8 = g6 << 2 | g6 >> 4, b8 = b5 << 3 | b5 >> 2;
  return r8 | g8 << 8 | b8 << 16 | 0xFFu << 24;
}

__device__ float key_depth(uint64_t key) {
  return __uint_as_float(static_cast<uint32_t>(key >> 32));
}

__device__ uint32_t compact_word(const Lattice& l, uint64_t key) {
  if (key == kBackground) return kCompactBackground;
  return lattice_index(l, key_depth(key)) << 16 | to_565(static_cast<uint32_t>(key));
}
// The key of a word; a reserved word (depth level 65535, not background) gives kBackground and
// sets *bad.
__device__ uint64_t compact_key(const Lattice& l, uint32_t word, bool* bad) {
  if (word == kCompactBackground) return kBackground;
  if (word >> 16 > kTopLevel) {
    *bad = true;
    return kBackground;
  }
  const uint32_t depth_bits = __float_as_uint(lattice_level(l, word >> 16));
  return uint64_t{depth_bits} << 32 | from_565(word & 0xFFFF);
}

__global__ void decode_compact_kernel(uint64_t* dst, const uint32_t* words, uint64_t count,
                                      Lattice l, bool combine, uint32_t* bad_word) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    bool bad = false;
    const uint64_t key = compact_key(l, words[i], &bad);
    if (bad) atomicCAS(bad_word, 0u, words[i]);
    dst[i] = combine ? umin(dst[i], key) : key;
  }
}

__global__ void encode_compact_kernel(uint32_t* words, const uint64_t* keys, uint64_t count,
                                      Lattice l) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x)
    words[i] = compact_word(l, keys[i]);
}

__global__ void quantize_kernel(uint64_t* keys, uint64_t count, Lattice l) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    bool bad = false;  // words made by compact_word are never reserved
    keys[i] = compact_key(l, compact_word(l, keys[i]), &bad);
  }
}

// One thread per covered key; its run is found by binary search over first_key.
__global__ void scatter_sparse_kernel(uint64_t* dst, const uint64_t* message,
                                      const uint64_t* first_key, const uint64_t* pixel,
                                      const uint64_t* source, uint32_t runs, uint64_t total,
                                      bool combine) {
  for (uint64_t k = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; k < total;
       k += uint64_t{gridDim.x} * blockDim.x) {
    uint32_t lo = 0, hi = runs;  // the last run r with first_key[r] <= k
    while (hi - lo > 1) {
      const uint32_t mid = (lo + hi) / 2;
      if (first_key[mid] <= k)
        lo = mid;
      else
        hi = mid;
    }
    const uint64_t offset = k - first_key[lo];
    const uint64_t key = message[source[lo] + offset];
    uint64_t& out = dst[pixel[lo] + offset];
    out = combine ? umin(out, key) : key;
  }
}

// Order-preserving code of a float's bits: unsigned order of codes = numeric order of floats.
__device__ uint32_t order_code(uint32_t bits) {
  return bits & 0x80000000u ? ~bits : bits | 0x80000000u;
}

__global__ void depth_range_kernel(const uint64_t* keys, uint64_t count, uint32_t* range) {
  uint32_t lo = 0xFFFFFFFFu, hi = 0;
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    const uint32_t bits = static_cast<uint32_t>(keys[i] >> 32);
    if (isfinite(__uint_as_float(bits))) {  // background (all ones) is NaN and skipped
      const uint32_t code = order_code(bits);
      lo = min(lo, code);
      hi = max(hi, code);
    }
  }
  for (int offset = 16; offset > 0; offset /= 2) {
    lo = min(lo, __shfl_down_sync(0xFFFFFFFFu, lo, offset));
    hi = max(hi, __shfl_down_sync(0xFFFFFFFFu, hi, offset));
  }
  if ((threadIdx.x & 31) == 0) {
    atomicMin(&range[0], lo);
    atomicMax(&range[1], hi);
  }
}

}  // namespace

Lattice make_lattice(float lo, float hi) {
  Lattice l;
  l.lo = lo;
  if (hi > lo) {  // as DepthLattice's constructor
    const double span = double{hi} - double{lo};
    l.scale = kTopLevel / span;
    l.step = span / kTopLevel;
  }
  return l;
}

void min_exact(uint64_t* dst, const uint64_t* src, uint64_t count, Stream stream) {
  if (count == 0) return;
  const bool aligned =
      (reinterpret_cast<uintptr_t>(dst) | reinterpret_cast<uintptr_t>(src)) % 16 == 0;
  if (aligned) {
    const uint64_t pairs = count / 2;
    if (pairs > 0)
      min_exact_vec2<<<blocks_for(pairs), kThreads, 0, stream>>>(
          reinterpret_cast<ulonglong2*>(dst), reinterpret_cast<const ulonglong2*>(src), pairs);
    if (count % 2) min_exact_scalar<<<1, 1, 0, stream>>>(dst + count - 1, src + count - 1, 1);
  } else {
    min_exact_scalar<<<blocks_for(count), kThreads, 0, stream>>>(dst, src, count);
  }
  check_launch("min_exact");
}

void decode_compact(uint64_t* dst, const uint32_t* words, uint64_t count, const Lattice& lattice,
                    bool combine, uint32_t* bad_word, Stream stream) {
  if (count == 0) return;
  decode_compact_kernel<<<blocks_for(count), kThreads, 0, stream>>>(dst, words, count, lattice,
                                                                    combine, bad_word);
  check_launch("decode_compact");
}

void encode_compact(uint32_t* words, const uint64_t* keys, uint64_t count, const Lattice& lattice,
                    Stream stream) {
  if (count == 0) return;
  encode_compact_kernel<<<blocks_for(count), kThreads, 0, stream>>>(words, keys, count, lattice);
  check_launch("encode_compact");
}

void quantize_compact(uint64_t* keys, uint64_t count, const Lattice& lattice, Stream stream) {
  if (count == 0) return;
  quantize_kernel<<<blocks_for(count), kThreads, 0, stream>>>(keys, count, lattice);
  check_launch("quantize_compact");
}

void scatter_sparse(uint64_t* dst, const uint64_t* message, const uint64_t* first_key,
                    const uint64_t* pixel, const uint64_t* source, uint32_t runs,
                    uint64_t total_keys, bool combine, Stream stream) {
  if (total_keys == 0 || runs == 0) return;
  scatter_sparse_kernel<<<blocks_for(total_keys), kThreads, 0, stream>>>(
      dst, message, first_key, pixel, source, runs, total_keys, combine);
  check_launch("scatter_sparse");
}

void depth_range(const uint64_t* keys, uint64_t count, uint32_t* range, Stream stream) {
  if (count == 0) return;
  depth_range_kernel<<<blocks_for(count), kThreads, 0, stream>>>(keys, count, range);
  check_launch("depth_range");
}

float depth_of_code(uint32_t code) {
  const uint32_t bits = code & 0x80000000u ? code & 0x7FFFFFFFu : ~code;
  float depth;
  std::memcpy(&depth, &bits, sizeof depth);
  return depth;
}

}  // namespace vki::cuda::kernels
