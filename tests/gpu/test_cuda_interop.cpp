// CUDA <-> Vulkan interop on the GPU CUDA uses: CUDA writes particles into Vulkan-allocated
// shared buffers, Vulkan reads and renders them, CUDA reads the rendered keys; a 1000-frame loop
// in which the whole simulation is enqueued ahead, so only the timeline semaphores keep frames
// from seeing a half-written step; the copy-in path. Skipped without a CUDA device.
#include <cuda_runtime.h>

#include <thread>

#include "cuda_interop/external_memory.hpp"
#include "cuda_interop/frame_handoff.hpp"
#include "cuda_interop/shared_keys.hpp"
#include "cuda_interop/shared_particles.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/gpu/gpu_test.hpp"
#include "tests/gpu/simulation_kernels.hpp"
#include "util/error.hpp"

namespace vki::test {
namespace {

constexpr uint64_t kSide = 16, kCount = kSide * kSide;
constexpr uint32_t kSize = 64;

FrameRequest request() {
  FrameRequest r;
  r.width = r.height = kSize;
  r.camera.eye = {0, 0, 30};
  r.camera.target = {0, 0, 0};
  r.camera.up = {0, 1, 0};
  return r;
}

Particles expected_particles(uint64_t step) {
  Particles p;
  p.input_was_float32 = true;
  for (uint64_t i = 0; i < kCount; ++i) {
    const Float4 s = expected_sphere(i, step, kSide);
    p.spheres.push_back({s.x, s.y, s.z, s.w});
  }
  return p;
}

// The keys the rasterizer leaves in its key buffer for `particles`, read through Vulkan.
std::vector<uint64_t> render_keys(ComputeRasterizer& rasterizer, const Particles& particles) {
  Frame frame;
  rasterizer.upload(particles, request(), frame);
  rasterizer.render_keys(request(), Payload::Color, frame);
  std::vector<uint64_t> keys(uint64_t{kSize} * kSize);
  rasterizer.key_buffer().read(std::as_writable_bytes(std::span(keys)));
  return keys;
}

// First index where the two particle sets differ, or -1.
int64_t first_difference(const Particles& a, const Particles& b) {
  if (a.size() != b.size()) return 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const Sphere &x = a.spheres[i], &y = b.spheres[i];
    if (x.x != y.x || x.y != y.y || x.z != y.z || x.radius != y.radius)
      return static_cast<int64_t>(i);
  }
  return -1;
}

class CudaInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    VKI_SKIP_WITHOUT_CUDA();
    messages_before_ = cuda_vulkan_context().validation_messages();
    ASSERT_EQ(cudaStreamCreate(&stream_), cudaSuccess);
  }
  void TearDown() override {
    if (!cuda_present() || !stream_) return;  // SetUp failed before it made the stream
    EXPECT_EQ(cudaStreamSynchronize(stream_), cudaSuccess);
    cudaStreamDestroy(stream_);
    EXPECT_EQ(cuda_vulkan_context().validation_messages(), messages_before_)
        << "the Vulkan validation layer reported messages during this test (see stderr)";
  }
  cudaStream_t stream_ = nullptr;
  uint64_t messages_before_ = 0;
};

TEST_F(CudaInterop, VulkanDeviceMatchesCudaUuid) {
  const std::string request = cuda::vulkan_device_request(0);
  EXPECT_EQ("uuid:" + vk::uuid_string(cuda_vulkan_context().info().uuid), request);
  EXPECT_TRUE(cuda_vulkan_context().info().external_memory_fd);
  EXPECT_TRUE(cuda_vulkan_context().info().external_semaphore_fd);
}

TEST_F(CudaInterop, CudaWritesVulkanRendersCudaReadsKeys) {
  vk::Context& context = cuda_vulkan_context();
  cuda::SharedParticles shared(context, {kCount, cuda::Precision::Float32, false});
  cuda::FrameHandoff handoff(context);
  handoff.begin_write(stream_, 1);
  write_step(shared.positions_as<Float4>(), kCount, 7, kSide, stream_);
  handoff.end_write(stream_, 1);
  ASSERT_TRUE(handoff.wait_written(1, 10'000'000'000ull)) << "step 1 not signalled within 10 s";
  const Particles seen = shared.read_particles(kCount);
  handoff.release(1);
  const Particles expected = expected_particles(7);
  ASSERT_EQ(first_difference(seen, expected), -1)
      << "Vulkan read particle " << first_difference(seen, expected)
      << " differently from what CUDA wrote";

  ComputeRasterizer rasterizer(context);
  const std::vector<uint64_t> reference = render_keys(rasterizer, expected);
  render_keys(rasterizer, seen);
  cuda::SharedKeyBuffer keys(context, kSize, kSize);
  keys.copy_from(rasterizer.key_buffer());
  std::vector<uint64_t> from_cuda(reference.size());
  ASSERT_EQ(cudaMemcpy(from_cuda.data(), keys.keys(), from_cuda.size() * 8, cudaMemcpyDeviceToHost),
            cudaSuccess);
  uint64_t covered = 0, mismatched = 0;
  for (size_t i = 0; i < reference.size(); ++i) {
    covered += reference[i] != ~uint64_t{0};
    mismatched += reference[i] != from_cuda[i];
  }
  EXPECT_GT(covered, reference.size() / 10) << "the test scene should cover the image";
  EXPECT_EQ(mismatched, 0u) << "keys CUDA read differ from Vulkan's at " << mismatched << " of "
                            << reference.size() << " pixels";

  // CUDA -> Vulkan for keys: CUDA overwrites the shared key buffer, Vulkan copies it back.
  ASSERT_EQ(cudaMemset(keys.keys(), 0, from_cuda.size() * 8), cudaSuccess);
  ASSERT_EQ(cudaDeviceSynchronize(), cudaSuccess);  // cudaMemset may return before it is done
  keys.copy_to(rasterizer.key_buffer());
  std::vector<uint64_t> back(reference.size(), 1);
  rasterizer.key_buffer().read(std::as_writable_bytes(std::span(back)));
  EXPECT_EQ(back, std::vector<uint64_t>(reference.size(), 0));
}

TEST_F(CudaInterop, ZeroCopyRenderFromSharedBuffersIntoCudaVisibleKeys) {
  // Nothing is copied: Vulkan renders the buffer CUDA wrote, into a key buffer CUDA imports.
  vk::Context& context = cuda_vulkan_context();
  cuda::SharedParticles shared(context, {kCount, cuda::Precision::Float32, false});
  cuda::FrameHandoff handoff(context);
  handoff.begin_write(stream_, 1);
  write_step(shared.positions_as<Float4>(), kCount, 3, kSide, stream_);
  handoff.end_write(stream_, 1);
  ASSERT_TRUE(handoff.wait_written(1, 10'000'000'000ull)) << "step 1 not signalled within 10 s";

  FrameRequest r = request();
  ComputeRasterizer rasterizer(context, RasterOptions{.exportable_keys = true});
  Frame frame;
  context.submit_and_wait([&](VkCommandBuffer cb) { shared.acquire(cb); });
  rasterizer.use_shared({&shared.positions_buffer(), nullptr, kCount, glm::dvec3(0.0)}, r, frame);
  rasterizer.render_keys(r, Payload::Id, frame);
  context.submit_and_wait([&](VkCommandBuffer cb) { shared.release(cb); });
  handoff.release(1);

  cuda::CudaExternalBuffer keys(rasterizer.key_buffer());
  std::vector<uint64_t> from_cuda(uint64_t{kSize} * kSize);
  ASSERT_EQ(cudaMemcpy(from_cuda.data(), keys.data(), from_cuda.size() * 8, cudaMemcpyDeviceToHost),
            cudaSuccess);
  ComputeRasterizer host(context);
  Frame expected;
  host.upload(expected_particles(3), r, expected);
  host.render_keys(r, Payload::Id, expected);
  std::vector<uint64_t> reference(from_cuda.size());
  host.key_buffer().read(std::as_writable_bytes(std::span(reference)));
  uint64_t covered = 0, id_mismatch = 0;
  for (size_t i = 0; i < reference.size(); ++i) {
    covered += reference[i] != ~uint64_t{0};
    id_mismatch += (reference[i] == ~uint64_t{0}) != (from_cuda[i] == ~uint64_t{0}) ||
                   uint32_t(reference[i]) != uint32_t(from_cuda[i]);
  }
  EXPECT_GT(covered, reference.size() / 10);
  // The host path rebases on the eye in double, the shared path in float32: IDs agree.
  EXPECT_LE(id_mismatch, reference.size() / 1000)
      << id_mismatch << " pixels show another particle than the host-uploaded render";
}

TEST_F(CudaInterop, ThousandFramesNeverTorn) {
  constexpr uint64_t kFrames = 1000;
  vk::Context& context = cuda_vulkan_context();
  cuda::SharedParticles shared(context, {kCount, cuda::Precision::Float32, false});
  cuda::FrameHandoff handoff(context);
  // The whole simulation is enqueued at once; its stream blocks on "released" between steps.
  std::thread simulation([&] {
    for (uint64_t step = 1; step <= kFrames; ++step) {
      handoff.begin_write(stream_, step);
      write_step(shared.positions_as<Float4>(), kCount, step, kSide, stream_);
      handoff.end_write(stream_, step);
    }
  });
  ComputeRasterizer rasterizer(context);
  uint64_t torn = 0, first_torn = 0, wrong_images = 0;
  for (uint64_t step = 1; step <= kFrames; ++step) {
    if (!handoff.wait_written(step, 10'000'000'000ull)) {
      ADD_FAILURE() << "step " << step << " not signalled within 10 s";
      handoff.release(kFrames);  // let the simulation run out
      break;
    }
    const Particles seen = shared.read_particles(kCount);
    handoff.release(step);
    const Particles expected = expected_particles(step);
    if (first_difference(seen, expected) >= 0 && torn++ == 0) first_torn = step;
    if (step % 50 == 0 && render_keys(rasterizer, seen) != render_keys(rasterizer, expected))
      ++wrong_images;
  }
  simulation.join();
  EXPECT_EQ(torn, 0u) << torn << " of " << kFrames
                      << " frames saw particles of another step or a half-written one, the first "
                         "at step "
                      << first_torn;
  EXPECT_EQ(wrong_images, 0u);
}

TEST_F(CudaInterop, CopyInFromSimulationArrays) {
  vk::Context& context = cuda_vulkan_context();
  cuda::SharedParticles shared(context, {kCount, cuda::Precision::Float32, false});
  Float4* own = nullptr;
  ASSERT_EQ(cudaMalloc(&own, kCount * sizeof(Float4)), cudaSuccess);
  write_step(own, kCount, 3, kSide, stream_);
  shared.copy_in(stream_, own, nullptr, kCount);
  const double ms = shared.last_copy_ms();  // also waits for the copy
  cudaFree(own);
  EXPECT_GT(ms, 0.0);
  EXPECT_LT(ms, 100.0) << "a 4 KiB device copy should not take " << ms << " ms";
  EXPECT_EQ(first_difference(shared.read_particles(kCount), expected_particles(3)), -1);
  EXPECT_THROW(shared.copy_in(stream_, own, nullptr, kCount + 1), UsageError);
}

TEST_F(CudaInterop, TypedPointersMustMatchTheLayout) {
  cuda::SharedParticles shared(cuda_vulkan_context(), {16, cuda::Precision::Float64, true});
  EXPECT_NE(shared.scalars(), nullptr);
  EXPECT_THROW(shared.positions_as<Float4>(), UsageError);  // 16 bytes, the layout has 32
  struct Double4 {
    double x, y, z, w;
  };
  EXPECT_EQ(static_cast<void*>(shared.positions_as<Double4>()), shared.positions());
  EXPECT_EQ(static_cast<void*>(shared.scalars_as<double>()), shared.scalars());
}

}  // namespace
}  // namespace vki::test
