// The in situ API with particles in CUDA memory: zero copy (vki_allocate_particles with
// VKI_MEMORY_CUDA, written by a CUDA kernel) and copy-in (vki_attach_particles with cudaMalloc
// arrays of float64 SoA and strided float32 AoS) must render the image that the same particles
// attached from host memory render (the host path rebases on the eye in double, the shared path
// in float32: at most 0.1% of the pixels may differ) and report the same float32 rounding; bad
// calls get clear errors. Without a CUDA device only the "no device" error is checked; everything
// else reports SKIPPED.
#include <cuda_runtime.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cuda_interop/vulkan_device.hpp"
#include "io/png_writer.hpp"
#include "tests/gpu/gpu_test.hpp"
#include "tests/gpu/simulation_kernels.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::test {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kSide = 40, kCount = kSide * kSide, kStep = 3;
constexpr uint32_t kSize = 160;

struct Context {
  vki_context* handle = nullptr;
  explicit Context(const std::string& output, const char* device = nullptr) {
    vki_config c = vki_config_default();
    c.width = c.height = kSize;
    c.validation = 1;
    std::strcpy(c.output, output.c_str());
    const std::string request = device ? device : cuda::vulkan_device_request(0);
    std::strcpy(c.device, request.c_str());
    status = vki_initialize(&c, &handle);
  }
  ~Context() {
    if (handle) vki_finalize(handle);
  }
  vki_status status;
};

std::string out_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "vkinsitu_test_insitu_cuda" / name;
  fs::create_directories(dir);
  return dir.string();
}

std::vector<uint8_t> read_png(const std::string& path) {
  uint32_t w = 0, h = 0;
  return read_png_rgba8(path, w, h);
}

// Fraction of pixels that differ, and of pixels that are not the background.
std::pair<double, double> differ_and_covered(const std::vector<uint8_t>& a,
                                             const std::vector<uint8_t>& b) {
  EXPECT_EQ(a.size(), b.size());
  size_t differ = 0, covered = 0;
  const size_t pixels = a.size() / 4;
  for (size_t i = 0; i < pixels; ++i) {
    differ += std::memcmp(&a[4 * i], &b[4 * i], 4) != 0;
    covered += std::memcmp(&a[4 * i], &a[0], 4) != 0;  // corner pixel: background
  }
  return {double(differ) / pixels, double(covered) / pixels};
}

std::vector<Float4> host_spheres() {
  std::vector<Float4> s(kCount);
  for (uint64_t i = 0; i < kCount; ++i) s[i] = expected_sphere(i, kStep, kSide);
  return s;
}

std::vector<float> host_scalars() {
  std::vector<float> s(kCount);
  for (uint64_t i = 0; i < kCount; ++i) s[i] = float(i % 97) / 96.0f;
  return s;
}

// Renders the host copy of the particles (float32 AoS, as the shared buffer holds them).
std::vector<uint8_t> render_from_host(vki_context* ctx, int64_t step,
                                      const std::vector<Float4>& spheres,
                                      const std::vector<float>& scalars,
                                      vki_frame_stats* host_stats = nullptr) {
  vki_particle_arrays a{};
  a.count = kCount;
  a.memory = VKI_MEMORY_HOST;
  a.xyz = {&spheres[0].x, VKI_FLOAT32, sizeof(Float4)};
  a.radius = {&spheres[0].w, VKI_FLOAT32, sizeof(Float4)};
  a.scalar = {scalars.data(), VKI_FLOAT32, 0};
  EXPECT_EQ(vki_attach_particles(ctx, &a), VKI_OK) << vki_last_error();
  vki_frame_stats stats{};
  EXPECT_EQ(vki_visualize(ctx, step, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, kCount);
  if (host_stats) *host_stats = stats;
  return read_png(stats.output);
}

// The GPU reduction's float32 report equals the host pass's over the same float32 values (the
// radius sum's order differs, so the ratio only to rounding).
void expect_same_float32_report(const vki_frame_stats& device, const vki_frame_stats& host) {
  EXPECT_GT(host.float32_position_step, 0) << "float32 host arrays are reported";
  EXPECT_EQ(device.float32_position_step, host.float32_position_step);
  EXPECT_NEAR(device.float32_step_per_radius, host.float32_step_per_radius,
              1e-12 * host.float32_step_per_radius);
}

void expect_same_image(const std::vector<uint8_t>& device, const std::vector<uint8_t>& host) {
  const auto [differ, covered] = differ_and_covered(device, host);
  EXPECT_GT(covered, 0.1) << "the host render is (nearly) blank";
  EXPECT_LE(differ, 0.001) << differ * 100 << "% of the pixels differ from the host render";
}

TEST(InsituCuda, WithoutACudaDeviceCudaMemoryIsAClearError) {
  if (cuda_present()) GTEST_SKIP() << "a CUDA device is present (checked by the other tests)";
  Context ctx("", "auto");
  ASSERT_EQ(ctx.status, VKI_OK) << vki_last_error();
  vki_particle_buffers b{};
  EXPECT_EQ(
      vki_allocate_particles(ctx.handle, 16, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, 1, &b),
      VKI_ERROR_UNSUPPORTED);
  EXPECT_NE(std::string(vki_last_error()).find("no CUDA device"), std::string::npos)
      << vki_last_error();
  EXPECT_EQ(b.x, nullptr);
}

TEST(InsituCuda, ZeroCopyRendersWhatTheHostPathRenders) {
  VKI_SKIP_WITHOUT_CUDA();
  const std::string dir = out_dir("zero_copy");
  Context ctx(dir + "/frame_{step}.png");
  ASSERT_EQ(ctx.status, VKI_OK) << vki_last_error();
  vki_particle_buffers b{};
  ASSERT_EQ(vki_allocate_particles(ctx.handle, kCount, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA,
                                   1, &b),
            VKI_OK)
      << vki_last_error();
  EXPECT_EQ(b.stride, 16u);
  EXPECT_EQ(static_cast<char*>(b.radius) - static_cast<char*>(b.x), 12);
  // The simulation writes on its own stream and does not synchronize: visualize must wait.
  cudaStream_t stream = nullptr;
  ASSERT_EQ(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking), cudaSuccess);
  write_step(static_cast<Float4*>(b.x), kCount, kStep, kSide, stream);
  const std::vector<float> scalars = host_scalars();
  ASSERT_EQ(cudaMemcpyAsync(b.scalar, scalars.data(), kCount * sizeof(float),
                            cudaMemcpyHostToDevice, stream),
            cudaSuccess);
  vki_frame_stats stats{};
  ASSERT_EQ(vki_visualize(ctx.handle, 1, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, kCount);
  EXPECT_EQ(stats.validation_messages, 0u);
  const std::vector<uint8_t> device = read_png(stats.output);
  vki_frame_stats host_stats{};
  expect_same_image(device, render_from_host(ctx.handle, 2, host_spheres(), scalars, &host_stats));
  expect_same_float32_report(stats, host_stats);
  cudaStreamDestroy(stream);
}

TEST(InsituCuda, CopyInFromCudaMallocArraysRendersWhatTheHostPathRenders) {
  VKI_SKIP_WITHOUT_CUDA();
  const std::string dir = out_dir("copy_in");
  Context ctx(dir + "/frame_{step}.png");
  ASSERT_EQ(ctx.status, VKI_OK) << vki_last_error();
  const std::vector<Float4> spheres = host_spheres();
  const std::vector<float> scalars = host_scalars();
  vki_frame_stats host_stats{};
  const std::vector<uint8_t> host = render_from_host(ctx.handle, 0, spheres, scalars, &host_stats);

  // float64 SoA, every component its own cudaMalloc array.
  std::vector<double> x(kCount), y(kCount), z(kCount), r(kCount), s(kCount);
  for (uint64_t i = 0; i < kCount; ++i)
    x[i] = spheres[i].x, y[i] = spheres[i].y, z[i] = spheres[i].z, r[i] = spheres[i].w,
    s[i] = scalars[i];
  double* dx = upload_to_device(x);
  double* dy = upload_to_device(y);
  double* dz = upload_to_device(z);
  double* dr = upload_to_device(r);
  double* ds = upload_to_device(s);
  vki_particle_arrays soa{};
  soa.count = kCount;
  soa.memory = VKI_MEMORY_CUDA;
  soa.x = {dx, VKI_FLOAT64, 0}, soa.y = {dy, VKI_FLOAT64, 0}, soa.z = {dz, VKI_FLOAT64, 0};
  soa.radius = {dr, VKI_FLOAT64, 0};
  soa.scalar = {ds, VKI_FLOAT64, 0};
  ASSERT_EQ(vki_attach_particles(ctx.handle, &soa), VKI_OK) << vki_last_error();
  vki_frame_stats stats{};
  ASSERT_EQ(vki_visualize(ctx.handle, 1, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, kCount);
  expect_same_image(read_png(stats.output), host);
  // float64 arrays, but rendered from the float32 shared buffers: the rounding is reported.
  expect_same_float32_report(stats, host_stats);

  // float32 AoS with a stride: xyz and radius read out of one float4 array.
  Float4* d4 = upload_to_device(spheres);
  float* dscalar = upload_to_device(scalars);
  vki_particle_arrays aos{};
  aos.count = kCount;
  aos.memory = VKI_MEMORY_CUDA;
  aos.xyz = {&d4->x, VKI_FLOAT32, sizeof(Float4)};
  aos.radius = {&d4->w, VKI_FLOAT32, sizeof(Float4)};
  aos.scalar = {dscalar, VKI_FLOAT32, 0};
  ASSERT_EQ(vki_attach_particles(ctx.handle, &aos), VKI_OK) << vki_last_error();
  ASSERT_EQ(vki_visualize(ctx.handle, 2, &stats), VKI_OK) << vki_last_error();
  expect_same_image(read_png(stats.output), host);
  EXPECT_EQ(stats.validation_messages, 0u);
  for (void* p : {(void*)dx, (void*)dy, (void*)dz, (void*)dr, (void*)ds, (void*)d4, (void*)dscalar})
    cudaFree(p);
}

TEST(InsituCuda, BadCudaCallsAreClearErrors) {
  VKI_SKIP_WITHOUT_CUDA();
  Context ctx("");
  ASSERT_EQ(ctx.status, VKI_OK) << vki_last_error();
  vki_particle_buffers b{};
  EXPECT_EQ(
      vki_allocate_particles(ctx.handle, 16, VKI_FLOAT64, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, 0, &b),
      VKI_ERROR_UNSUPPORTED);
  EXPECT_NE(std::string(vki_last_error()).find("VKI_FLOAT32 VKI_LAYOUT_AOS"), std::string::npos)
      << vki_last_error();
  EXPECT_EQ(
      vki_allocate_particles(ctx.handle, 16, VKI_FLOAT32, VKI_LAYOUT_SOA, VKI_MEMORY_CUDA, 0, &b),
      VKI_ERROR_UNSUPPORTED);
  // Host arrays passed as CUDA memory: refused at attach, never handed to a kernel.
  std::vector<float> host(3 * 16, 1.0f);
  vki_particle_arrays a{};
  a.count = 16;
  a.memory = VKI_MEMORY_CUDA;
  a.xyz = {host.data(), VKI_FLOAT32, 0};
  a.constant_radius = 0.5;
  EXPECT_EQ(vki_attach_particles(ctx.handle, &a), VKI_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(vki_last_error()).find("not CUDA device memory"), std::string::npos)
      << vki_last_error();
  vki_frame_stats stats{};
  EXPECT_EQ(vki_visualize(ctx.handle, 0, &stats), VKI_ERROR_INVALID_STATE);
}

TEST(InsituCuda, CudaMemoryOnAnotherVulkanDeviceIsAClearError) {
  VKI_SKIP_WITHOUT_CUDA();
  Context ctx("", "cpu");
  if (ctx.status != VKI_OK) GTEST_SKIP() << "no CPU Vulkan device (lavapipe): " << vki_last_error();
  vki_particle_buffers b{};
  EXPECT_EQ(
      vki_allocate_particles(ctx.handle, 16, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, 0, &b),
      VKI_ERROR_UNSUPPORTED);
  EXPECT_NE(std::string(vki_last_error()).find("is not the current CUDA device"), std::string::npos)
      << vki_last_error();
}

}  // namespace
}  // namespace vki::test
