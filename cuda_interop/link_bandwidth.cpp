#include "cuda_interop/link_bandwidth.hpp"

#include <cuda_runtime.h>

#include <cmath>
#include <string>

#include "cuda_interop/cuda_check.hpp"

namespace vki::cuda {
namespace {

constexpr size_t kBytes = 64 << 20;
constexpr double kSameDevice = 1e4;  // GB/s for ranks sharing a device: faster than any link

double two_digits(double v) {
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::round(v / scale) * scale;
}

// GB/s of a kBytes copy from `from` to `to`, best of three.
double copy_gbps(int from, int to) {
  int can = 0;
  VKI_CUDA_CHECK(cudaDeviceCanAccessPeer(&can, from, to));
  VKI_CUDA_CHECK(cudaSetDevice(from));
  if (can) {
    cudaError_t e = cudaDeviceEnablePeerAccess(to, 0);
    if (e == cudaErrorPeerAccessAlreadyEnabled)
      cudaGetLastError();  // clears it
    else
      VKI_CUDA_CHECK(e);
  }
  void *src = nullptr, *dst = nullptr;
  VKI_CUDA_CHECK(cudaMalloc(&src, kBytes));
  VKI_CUDA_CHECK(cudaSetDevice(to));
  VKI_CUDA_CHECK(cudaMalloc(&dst, kBytes));
  VKI_CUDA_CHECK(cudaSetDevice(from));
  cudaEvent_t begin, end;
  VKI_CUDA_CHECK(cudaEventCreate(&begin));
  VKI_CUDA_CHECK(cudaEventCreate(&end));
  float best_ms = INFINITY;
  for (int i = 0; i < 4; ++i) {  // the first is a warm-up
    VKI_CUDA_CHECK(cudaEventRecord(begin));
    VKI_CUDA_CHECK(cudaMemcpyPeerAsync(dst, to, src, from, kBytes));
    VKI_CUDA_CHECK(cudaEventRecord(end));
    VKI_CUDA_CHECK(cudaEventSynchronize(end));
    float ms = 0;
    VKI_CUDA_CHECK(cudaEventElapsedTime(&ms, begin, end));
    if (i > 0) best_ms = std::fmin(best_ms, ms);
  }
  cudaEventDestroy(begin);
  cudaEventDestroy(end);
  cudaFree(src);
  VKI_CUDA_CHECK(cudaSetDevice(to));
  cudaFree(dst);
  VKI_CUDA_CHECK(cudaSetDevice(from));
  return kBytes / (best_ms * 1e6);
}

}  // namespace

composite::LinkBandwidth measure_link_bandwidth(composite::Transport& control, int device) {
  const std::vector<std::string> devices = control.all_gather(std::to_string(device));
  const int n = control.size();
  std::string row;
  for (int peer = 0; peer < n; ++peer) {
    const int other = std::stoi(devices[static_cast<size_t>(peer)]);
    const double gbps = other == device ? kSameDevice : two_digits(copy_gbps(device, other));
    row += std::to_string(gbps) + " ";
  }
  VKI_CUDA_CHECK(cudaSetDevice(device));
  const std::vector<std::string> rows = control.all_gather(row);
  composite::LinkBandwidth links{n, std::vector<double>(static_cast<size_t>(n) * n)};
  for (int a = 0; a < n; ++a) {
    size_t at = 0;
    for (int b = 0; b < n; ++b) {
      size_t used = 0;
      links.gbps[static_cast<size_t>(a) * n + b] = std::stod(rows[a].substr(at), &used);
      at += used;
    }
  }
  // A link is as fast as its slower direction.
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      double v = std::fmin(links.at(a, b), links.at(b, a));
      links.gbps[static_cast<size_t>(a) * n + b] = links.gbps[static_cast<size_t>(b) * n + a] = v;
    }
  return links;
}

}  // namespace vki::cuda
