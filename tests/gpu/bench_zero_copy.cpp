// Zero copy versus copy-in through the public C API, per frame, on the CUDA device: the same
// particles rendered from buffers vki_allocate_particles gave (the simulation writes them in
// place) and from the simulation's own cudaMalloc arrays (copied in every frame: float32 AoS
// float4, and float64 SoA as many DEM codes keep them). Prints one JSON line per variant with
// the medians of vki_frame_stats; the copy-in cost is its prepare_ms (the gather kernel and the
// bounds reduction) minus zero copy's. No output files; no assertions (numbers go to the docs).
//   bench_zero_copy [PARTICLES=6000000] [WIDTHxHEIGHT=1024x1024] [FRAMES=30]
#include <cuda_runtime.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cuda_interop/vulkan_device.hpp"
#include "device_upload.hpp"
#include "io/generators.hpp"
#include "vkinsitu/vkinsitu.h"

namespace {

void check(cudaError_t result, const char* what) {
  if (result == cudaSuccess) return;
  std::fprintf(stderr, "bench_zero_copy: %s: %s\n", what, cudaGetErrorString(result));
  std::exit(1);
}

void check(vki_status status, const char* what) {
  if (status == VKI_OK) return;
  std::fprintf(stderr, "bench_zero_copy: %s: %s\n", what, vki_last_error());
  std::exit(1);
}

template <class T>
T* to_device(const std::vector<T>& host) {
  T* device = nullptr;
  check(vki::test::copy_to_new_device_memory(host, &device), "upload");
  return device;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Medians {
  double prepare, render, total;
};

// `frames` frames after one warm-up; `before_frame` plays the simulation's part.
template <class BeforeFrame>
Medians run_frames(vki_context* ctx, int frames, BeforeFrame before_frame) {
  std::vector<double> prepare, render, total;
  for (int i = 0; i <= frames; ++i) {
    before_frame();
    vki_frame_stats stats{};
    check(vki_visualize(ctx, i, &stats), "vki_visualize");
    if (i == 0) continue;
    prepare.push_back(stats.prepare_ms);
    render.push_back(stats.render_ms);
    total.push_back(stats.total_ms);
  }
  return {median(prepare), median(render), median(total)};
}

void print(const char* variant, uint64_t n, const char* size, const Medians& m, double copied,
           const Medians& zero) {
  const double extra = m.prepare - zero.prepare;
  std::printf(
      "{\"variant\": \"%s\", \"particles\": %llu, \"size\": \"%s\", \"prepare_ms\": %.3f, "
      "\"render_ms\": %.3f, \"total_ms\": %.3f, \"bytes_copied_in\": %.0f, "
      "\"copy_in_cost_ms\": %.3f, \"copy_in_GBps\": %.1f}\n",
      variant, static_cast<unsigned long long>(n), size, m.prepare, m.render, m.total, copied,
      extra, extra > 0 && copied > 0 ? copied / extra / 1e6 : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const uint64_t n = argc > 1 ? std::stoull(argv[1]) : 6000000;
  const char* size = argc > 2 ? argv[2] : "1024x1024";
  const int frames = argc > 3 ? std::stoi(argv[3]) : 30;
  int devices = 0;
  if (cudaGetDeviceCount(&devices) != cudaSuccess || devices == 0) {
    std::printf("{\"skipped\": \"no CUDA device\"}\n");
    return 0;
  }
  vki_config c = vki_config_default();
  if (std::sscanf(size, "%ux%u", &c.width, &c.height) != 2) {
    std::fprintf(stderr, "bench_zero_copy: size %s: expected WIDTHxHEIGHT\n", size);
    return 2;
  }
  c.output[0] = '\0';
  c.color_by = VKI_COLOR_SCALAR;
  std::strcpy(c.device, vki::cuda::vulkan_device_request(0).c_str());
  vki_context* ctx = nullptr;
  check(vki_initialize(&c, &ctx), "vki_initialize");

  const vki::Particles p = vki::random_particles(n, 1);
  std::vector<float> aos(4 * n), scalar32(n);
  std::vector<double> soa(5 * n);  // x[], y[], z[], r[], s[]
  for (uint64_t i = 0; i < n; ++i) {
    const vki::Sphere& s = p.spheres[i];
    const double v[5] = {s.x, s.y, s.z, s.radius, p.scalar[i]};
    for (int k = 0; k < 4; ++k) aos[4 * i + k] = float(v[k]);
    scalar32[i] = float(v[4]);
    for (int k = 0; k < 5; ++k) soa[k * n + i] = v[k];
  }

  // Zero copy: the buffers are the simulation's; it writes them in place (a device copy here
  // stands in for its step, before the frame and outside vkinsitu's time).
  vki_particle_buffers b{};
  check(vki_allocate_particles(ctx, n, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, 1, &b),
        "vki_allocate_particles");
  float* d_aos = to_device(aos);
  float* d_scalar = to_device(scalar32);
  const Medians zero = run_frames(ctx, frames, [&] {
    check(cudaMemcpy(b.x, d_aos, 16 * n, cudaMemcpyDeviceToDevice), "step");
    check(cudaMemcpy(b.scalar, d_scalar, 4 * n, cudaMemcpyDeviceToDevice), "step");
  });
  print("zero-copy", n, size, zero, 0, zero);

  vki_particle_arrays a{};
  a.count = n;
  a.memory = VKI_MEMORY_CUDA;
  a.xyz = {d_aos, VKI_FLOAT32, 16};
  a.radius = {d_aos + 3, VKI_FLOAT32, 16};
  a.scalar = {d_scalar, VKI_FLOAT32, 0};
  check(vki_attach_particles(ctx, &a), "vki_attach_particles (float32 AoS)");
  print("copy-in float32 AoS", n, size, run_frames(ctx, frames, [] {}), 20.0 * n, zero);

  double* d_soa = to_device(soa);
  vki_particle_arrays s{};
  s.count = n;
  s.memory = VKI_MEMORY_CUDA;
  s.x = {d_soa, VKI_FLOAT64, 0}, s.y = {d_soa + n, VKI_FLOAT64, 0};
  s.z = {d_soa + 2 * n, VKI_FLOAT64, 0}, s.radius = {d_soa + 3 * n, VKI_FLOAT64, 0};
  s.scalar = {d_soa + 4 * n, VKI_FLOAT64, 0};
  check(vki_attach_particles(ctx, &s), "vki_attach_particles (float64 SoA)");
  print("copy-in float64 SoA", n, size, run_frames(ctx, frames, [] {}), 40.0 * n, zero);

  check(vki_finalize(ctx), "vki_finalize");
  for (void* ptr : {(void*)d_aos, (void*)d_scalar, (void*)d_soa}) cudaFree(ptr);
  return 0;
}
