// The Vulkan core on the real device (lavapipe in CI, the GPU on a GPU machine): context
// features, buffer round trips for each intent, timeline semaphores, timestamps, export.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <numeric>

#include "shaders/spirv.hpp"
#include "tests/support/test_context.hpp"
#include "util/error.hpp"
#include "vk/buffer.hpp"
#include "vk/check.hpp"
#include "vk/compute_pipeline.hpp"
#include "vk/timeline.hpp"
#include "vk/timestamps.hpp"

namespace vki::test {
namespace {

class VkCore : public ValidatedTest {};

TEST_F(VkCore, ContextHasRequiredFeaturesAndValidation) {
  EXPECT_TRUE(vk::missing_required_features(context().info()).empty());
  EXPECT_TRUE(context().validation_enabled());
}

TEST_F(VkCore, BufferRoundTripsForEveryIntent) {
  std::vector<uint32_t> data(100000);
  std::iota(data.begin(), data.end(), 7u);
  for (vk::MemoryIntent intent :
       {vk::MemoryIntent::DeviceLocal, vk::MemoryIntent::Upload, vk::MemoryIntent::Readback}) {
    vk::Buffer buffer(context(), data.size() * 4 + 64, intent);
    buffer.upload(std::as_bytes(std::span(data)), 64);
    std::vector<uint32_t> back(data.size());
    buffer.read(std::as_writable_bytes(std::span(back)), 64);
    EXPECT_EQ(back, data);
    EXPECT_NE(buffer.address(), 0u);
  }
}

// With validation on, new host-visible memory holds 0xa5 bytes, not what fresh pages happen to
// hold, so shaders that read what nothing wrote go wrong in every test (vk/buffer.cpp).
TEST_F(VkCore, ValidationPoisonsNewHostVisibleMemory) {
  for (vk::MemoryIntent intent :
       {vk::MemoryIntent::DeviceLocal, vk::MemoryIntent::Upload, vk::MemoryIntent::Readback}) {
    vk::Buffer buffer(context(), 1000, intent);
    if (!buffer.host_visible()) continue;  // device-only memory (a GPU's) is left as it comes
    const auto* bytes = static_cast<const uint8_t*>(buffer.mapped());
    EXPECT_TRUE(std::all_of(bytes, bytes + 1000, [](uint8_t b) { return b == 0xa5; }));
  }
}

// Copies of several MiB run on all cores (vk/buffer.cpp, parallel_copy): an odd size at an odd
// offset, split into ranges that start and end anywhere, must still land byte for byte.
TEST_F(VkCore, LargeOddCopiesRoundTripOnEveryCore) {
  const size_t bytes = (size_t{9} << 20) + 3, offset = 5;
  std::vector<std::byte> data(bytes);
  for (size_t i = 0; i < bytes; ++i) data[i] = std::byte(uint8_t(i * 131 + (i >> 20)));
  for (vk::MemoryIntent intent : {vk::MemoryIntent::DeviceLocal, vk::MemoryIntent::Readback}) {
    vk::Buffer buffer(context(), bytes + offset, intent);
    buffer.upload(data, offset);
    std::vector<std::byte> back(bytes);
    vk::Buffer staging;
    buffer.read(back, staging, offset);
    EXPECT_TRUE(back == data);
  }
}

// A caller's staging buffers are made once and kept (a pinned allocation per copy costs more
// than the copy); memory the host sees needs none.
TEST_F(VkCore, StagingBuffersAreKeptBetweenCopies) {
  std::vector<uint64_t> data(70000), back(data.size());
  for (vk::MemoryIntent intent : {vk::MemoryIntent::DeviceLocal, vk::MemoryIntent::Upload}) {
    vk::Buffer buffer(context(), data.size() * 8 + 8, intent), up, down;
    std::iota(data.begin(), data.end(), 3ull << 40);
    buffer.upload(std::as_bytes(std::span(data)), up, 8);
    buffer.read(std::as_writable_bytes(std::span(back)), down, 8);
    EXPECT_EQ(back, data);
    const VkBuffer up_handle = up.handle(), down_handle = down.handle();
    EXPECT_EQ(bool(up), !buffer.host_visible());
    EXPECT_EQ(bool(down), !buffer.host_visible());
    std::iota(data.begin(), data.end(), 5ull << 40);
    buffer.upload(std::as_bytes(std::span(data).first(1000)), up, 8);
    buffer.read(std::as_writable_bytes(std::span(back).first(1000)), down, 8);
    EXPECT_TRUE(std::equal(back.begin(), back.begin() + 1000, data.begin()));
    EXPECT_EQ(up.handle(), up_handle) << "a smaller upload reuses its staging";
    EXPECT_EQ(down.handle(), down_handle) << "a smaller read reuses its staging";
  }
}

TEST_F(VkCore, GpuCopyBetweenBuffersIsSeenAfterSubmit) {
  std::vector<uint64_t> data(4096);
  std::iota(data.begin(), data.end(), 1ull << 40);
  vk::Buffer a(context(), data.size() * 8, vk::MemoryIntent::DeviceLocal);
  vk::Buffer b(context(), data.size() * 8, vk::MemoryIntent::DeviceLocal);
  a.upload(std::as_bytes(std::span(data)));
  context().submit_and_wait([&](VkCommandBuffer cb) {
    VkBufferCopy region{0, 0, data.size() * 8};
    vkCmdCopyBuffer(cb, a.handle(), b.handle(), 1, &region);
  });
  std::vector<uint64_t> back(data.size());
  b.read(std::as_writable_bytes(std::span(back)));
  EXPECT_EQ(back, data);
}

TEST_F(VkCore, OverrunsAreRefused) {
  vk::Buffer buffer(context(), 16, vk::MemoryIntent::Upload);
  std::vector<std::byte> bytes(17);
  EXPECT_THROW(buffer.upload(bytes), Error);
  EXPECT_THROW(buffer.read(bytes), Error);
}

TEST_F(VkCore, OversizedAllocationNamesTheLimit) {
  uint64_t too_big = context().info().max_memory_allocation_size + 1;
  try {
    vk::Buffer buffer(context(), too_big, vk::MemoryIntent::DeviceLocal);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("largest allocation"), std::string::npos) << e.what();
  }
}

TEST_F(VkCore, ExportableMemoryGivesAnFd) {
  if (!context().info().external_memory_fd) GTEST_SKIP() << "no VK_KHR_external_memory_fd";
  vk::Buffer buffer(context(), 1 << 20, vk::MemoryIntent::Exportable);
  int fd = buffer.export_fd();
  EXPECT_GE(fd, 0);
  close(fd);
  vk::Buffer plain(context(), 64, vk::MemoryIntent::DeviceLocal);
  EXPECT_THROW(plain.export_fd(), Error);
}

TEST_F(VkCore, TimelineSemaphoreHostSignalAndWait) {
  vk::TimelineSemaphore timeline(context(), 3);
  EXPECT_EQ(timeline.value(), 3u);
  EXPECT_FALSE(timeline.wait(4, 1000000));  // 1 ms: nobody signals 4
  timeline.signal(10);
  EXPECT_TRUE(timeline.wait(4, 0));
  EXPECT_EQ(timeline.value(), 10u);
}

TEST_F(VkCore, TimelineSemaphoreSignalledByTheGpu) {
  vk::TimelineSemaphore timeline(context(), 0);
  uint64_t value = 5;
  auto timeline_info =
      vk::make<VkTimelineSemaphoreSubmitInfo>(VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO);
  timeline_info.signalSemaphoreValueCount = 1;
  timeline_info.pSignalSemaphoreValues = &value;
  auto submit = vk::make<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO, &timeline_info);
  VkSemaphore handle = timeline.handle();
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &handle;
  vk::check(vkQueueSubmit(context().queue(), 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
  EXPECT_TRUE(timeline.wait(5, 5'000'000'000ull));
  EXPECT_EQ(timeline.value(), 5u);
}

TEST_F(VkCore, TimestampsMeasureGpuWork) {
  vk::Timestamps timestamps(context(), 2);
  if (!timestamps.supported()) GTEST_SKIP() << "the compute queue has no timestamps";
  vk::Buffer buffer(context(), 64 << 20, vk::MemoryIntent::DeviceLocal);
  context().submit_and_wait([&](VkCommandBuffer cb) {
    timestamps.reset(cb);
    timestamps.write(cb, 0);
    vkCmdFillBuffer(cb, buffer.handle(), 0, VK_WHOLE_SIZE, 0x12345678u);
    timestamps.write(cb, 1);
  });
  std::optional<double> ms = timestamps.elapsed_ms(0, 1);
  ASSERT_TRUE(ms.has_value());
  EXPECT_GE(*ms, 0.0);
  EXPECT_LT(*ms, 10000.0);
}

// ContextOptions::pipeline_statistics: where the device reports them (NVIDIA), each pipeline has
// some, a register count among them; where not (lavapipe 22.3), the context works without and
// none are reported. Off by default.
TEST_F(VkCore, PipelineStatisticsWhereTheDeviceHasThem) {
  // The shade pass: its push constants are the RasterParams address (common/raster.glsl).
  const uint32_t push_bytes = sizeof(uint64_t);
  EXPECT_FALSE(context().pipeline_statistics_enabled());
  vk::Context plain(vk::ContextOptions{.validation = true});
  EXPECT_TRUE(plain.pipeline(shaders::shade(), push_bytes).statistics().empty());
  vk::Context asking(vk::ContextOptions{.validation = true, .pipeline_statistics = true});
  const vk::ComputePipeline& shade = asking.pipeline(shaders::shade(), push_bytes);
  const std::vector<vk::PipelineStatistic> stats = shade.statistics();
  EXPECT_EQ(stats.empty(), !asking.pipeline_statistics_enabled());
  const bool nvidia = asking.info().vendor_id == 0x10de;
  if (nvidia) {
    EXPECT_TRUE(asking.pipeline_statistics_enabled());
    EXPECT_TRUE(std::any_of(stats.begin(), stats.end(), [](const vk::PipelineStatistic& s) {
      return s.name.find("egister") != std::string::npos && s.value > 0;
    }));
  }
  ASSERT_EQ(asking.pipelines().size(), 1u);
  EXPECT_EQ(asking.pipelines()[0], &shade);
  EXPECT_EQ(plain.validation_messages() + asking.validation_messages(), 0u);
}

// Reports name a pipeline by its shader.
TEST(ShaderNames, NameTheEmbeddedShaders) {
  EXPECT_EQ(shaders::name_of(shaders::rasterize_occluded_list()), "rasterize_occluded_list");
  EXPECT_EQ(shaders::name_of(shaders::combine()), "combine");
  EXPECT_EQ(shaders::name_of(shaders::sphere_ray()), "sphere_ray");
  const uint32_t not_a_shader[] = {0x07230203u};
  EXPECT_EQ(shaders::name_of(not_a_shader), "");
}

TEST(Grid, SplitsLargeDispatchesWithinTheLimit) {
  EXPECT_EQ(vk::grid_for(0, 65535).x, 0u);
  vk::Grid g = vk::grid_for(10, 65535);
  EXPECT_EQ(g.x, 10u);
  EXPECT_EQ(g.y, 1u);
  for (uint64_t groups : {65535ull, 65536ull, 1000000ull, 7812500ull}) {
    g = vk::grid_for(groups, 65535);
    EXPECT_LE(g.x, 65535u);
    EXPECT_LE(g.y, 65535u);
    EXPECT_GE(uint64_t{g.x} * g.y, groups);
    EXPECT_LT(uint64_t{g.x} * g.y - groups, g.y);  // waste is under one row
  }
  EXPECT_THROW(vk::grid_for(65535ull * 65535ull + 1, 65535), Error);
}

}  // namespace
}  // namespace vki::test
