#include <cfloat>
#include <cmath>

#include "insitu/cuda_particle_kernels.hpp"

namespace vki::insitu::kernels {
namespace {

constexpr int kThreads = 256;

__device__ double load(const Component& c, uint64_t i) {
  const char* p = static_cast<const char*>(c.data) + i * c.stride;
  return c.is_double ? *reinterpret_cast<const double*>(p)
                     : static_cast<double>(*reinterpret_cast<const float*>(p));
}

__global__ void gather_kernel(GatherSource s, float4* spheres, float* scalars) {
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < s.count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    const double r = s.radius.data ? load(s.radius, i) : s.constant_radius;
    spheres[i] =
        make_float4(float(load(s.x, i)), float(load(s.y, i)), float(load(s.z, i)), float(r));
    if (scalars) scalars[i] = float(load(s.scalar, i));
  }
}

__device__ void fold(Summary& into, const Summary& other) {
  into.valid += other.valid;
  for (int k = 0; k < 3; ++k) {
    into.lo[k] = fmin(into.lo[k], other.lo[k]);
    into.hi[k] = fmax(into.hi[k], other.hi[k]);
  }
  into.scalar_lo = fmin(into.scalar_lo, other.scalar_lo);
  into.scalar_hi = fmax(into.scalar_hi, other.scalar_hi);
  into.largest = fmax(into.largest, other.largest);
  into.radius_sum += other.radius_sum;
}

// The same validity rule and arithmetic (float widened to double) as particle_bounds() and
// scalar_range() on the host, so both paths fit the same camera to the bit.
__global__ void summarize_kernel(const float4* spheres, const float* scalars, uint64_t count,
                                 Summary* partial) {
  Summary mine{
      0, {INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}, INFINITY, -INFINITY, 0,
      0};
  for (uint64_t i = blockIdx.x * uint64_t{blockDim.x} + threadIdx.x; i < count;
       i += uint64_t{gridDim.x} * blockDim.x) {
    const float4 s = spheres[i];
    const double c[3] = {s.x, s.y, s.z}, r = s.w;
    if (isfinite(c[0]) && isfinite(c[1]) && isfinite(c[2]) && isfinite(r) && r > 0) {
      ++mine.valid;
      for (int k = 0; k < 3; ++k) {
        mine.lo[k] = fmin(mine.lo[k], c[k] - r);
        mine.hi[k] = fmax(mine.hi[k], c[k] + r);
        mine.largest = fmax(mine.largest, fabs(c[k]));
      }
      mine.radius_sum += r;
    }
    if (scalars && isfinite(scalars[i])) {
      mine.scalar_lo = fmin(mine.scalar_lo, double(scalars[i]));
      mine.scalar_hi = fmax(mine.scalar_hi, double(scalars[i]));
    }
  }
  __shared__ Summary block[kThreads];
  block[threadIdx.x] = mine;
  __syncthreads();
  for (int half = kThreads / 2; half > 0; half /= 2) {
    if (threadIdx.x < half) fold(block[threadIdx.x], block[threadIdx.x + half]);
    __syncthreads();
  }
  if (threadIdx.x == 0) partial[blockIdx.x] = block[0];
}

}  // namespace

void gather(const GatherSource& source, void* spheres, float* scalars, CUstream_st* stream) {
  if (source.count == 0) return;
  const uint64_t blocks = (source.count + kThreads - 1) / kThreads;
  gather_kernel<<<unsigned(blocks < 65535 ? blocks : 65535), kThreads, 0, stream>>>(
      source, static_cast<float4*>(spheres), scalars);
}

void summarize(const void* spheres, const float* scalars, uint64_t count, Summary* partial,
               CUstream_st* stream) {
  summarize_kernel<<<kSummaryBlocks, kThreads, 0, stream>>>(static_cast<const float4*>(spheres),
                                                            scalars, count, partial);
}

}  // namespace vki::insitu::kernels
