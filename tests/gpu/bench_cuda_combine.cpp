// CUDA combine throughput against the device's own copy bandwidth: min_exact moves 24 bytes a
// key (read both, write one), a cudaMemcpy D2D moves 16 (read, write); both are reported as
// GB/s of traffic, and the ratio is the fraction of measured HBM bandwidth the combine reaches
// (target >= 0.8 on an H100). Prints one JSON line; no assertions (numbers go to the docs).
#include <cuda_runtime.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cuda_interop/combine_kernels.hpp"

namespace {

void check(cudaError_t result, const char* what) {
  if (result == cudaSuccess) return;
  std::fprintf(stderr, "bench_cuda_combine: %s: %s\n", what, cudaGetErrorString(result));
  std::exit(1);
}

template <class Work>
double best_ms(Work work, int repeats) {
  cudaEvent_t start, stop;
  check(cudaEventCreate(&start), "cudaEventCreate");
  check(cudaEventCreate(&stop), "cudaEventCreate");
  work();  // warm up
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    check(cudaEventRecord(start), "cudaEventRecord");
    work();
    check(cudaEventRecord(stop), "cudaEventRecord");
    check(cudaEventSynchronize(stop), "cudaEventSynchronize");
    float ms = 0;
    check(cudaEventElapsedTime(&ms, start, stop), "cudaEventElapsedTime");
    best = std::min(best, double{ms});
  }
  cudaEventDestroy(start);
  cudaEventDestroy(stop);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const uint64_t keys = argc > 1 ? std::stoull(argv[1]) : (uint64_t{1} << 27);  // 1 GiB a side
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess || devices == 0) {
    std::printf("{\"skipped\": \"no CUDA device\"}\n");
    return 0;
  }
  uint64_t *dst = nullptr, *src = nullptr;
  check(cudaMalloc(&dst, keys * 8), "cudaMalloc dst");
  check(cudaMalloc(&src, keys * 8), "cudaMalloc src");
  check(cudaMemset(dst, 0x7F, keys * 8), "cudaMemset");
  check(cudaMemset(src, 0x3F, keys * 8), "cudaMemset");
  const double copy_ms = best_ms(
      [&] { check(cudaMemcpyAsync(dst, src, keys * 8, cudaMemcpyDeviceToDevice), "copy"); }, 10);
  const double min_ms =
      best_ms([&] { vki::cuda::kernels::min_exact(dst, src, keys, nullptr); }, 10);
  const double copy_gbs = 16.0 * keys / copy_ms / 1e6, min_gbs = 24.0 * keys / min_ms / 1e6;
  cudaDeviceProp prop;
  check(cudaGetDeviceProperties(&prop, 0), "cudaGetDeviceProperties");
  std::printf(
      "{\"device\": \"%s\", \"keys\": %llu, \"copy_d2d_ms\": %.4f, \"copy_d2d_GBps\": %.1f, "
      "\"min_exact_ms\": %.4f, \"min_exact_GBps\": %.1f, \"fraction_of_copy\": %.3f}\n",
      prop.name, static_cast<unsigned long long>(keys), copy_ms, copy_gbs, min_ms, min_gbs,
      min_gbs / copy_gbs);
  cudaFree(dst);
  cudaFree(src);
  return 0;
}
