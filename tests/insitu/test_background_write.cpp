// `write_in_background`: the files are the ones a synchronous run writes, complete once the next
// writing vki_visualize or vki_finalize returns; a failed background write is that call's
// VKI_ERROR_IO naming the file, and leaves no partial file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/generators.hpp"
#include "io/png_writer.hpp"
#include "vkinsitu/vkinsitu.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  fs::path dir =
      fs::temp_directory_path() / ("vkinsitu_background_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

class BackgroundWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    particles_ = vki::random_particles(400, 3);
    for (const vki::Sphere& s : particles_.spheres)
      xyzr_.insert(xyzr_.end(), {s.x, s.y, s.z, s.radius});
    scalar_.assign(particles_.size(), 0.0);
  }

  // A context writing to `dir`/frame_{step}.png, in the background or not, with the particles
  // attached, coloured by a scalar that changes every step.
  vki_context* open(const fs::path& dir, bool background) {
    vki_config c = vki_config_default();
    c.width = 64;
    c.height = 48;
    c.validation = 1;
    c.write_in_background = background ? 1 : 0;
    c.color_by = VKI_COLOR_SCALAR;
    c.fixed_scalar_range = 1;
    c.scalar_range[0] = 0, c.scalar_range[1] = 4;
    std::strcpy(c.output, (dir / "frame_{step}.png").c_str());
    vki_context* ctx = nullptr;
    EXPECT_EQ(vki_initialize(&c, &ctx), VKI_OK) << vki_last_error();
    vki_particle_arrays a{};
    a.count = particles_.size();
    a.xyz = {xyzr_.data(), VKI_FLOAT64, 4 * sizeof(double)};
    a.radius = {xyzr_.data() + 3, VKI_FLOAT64, 4 * sizeof(double)};
    a.scalar = {scalar_.data(), VKI_FLOAT64, 0};
    EXPECT_EQ(vki_attach_particles(ctx, &a), VKI_OK) << vki_last_error();
    return ctx;
  }

  vki_status step(vki_context* ctx, int64_t step, vki_frame_stats& stats) {
    scalar_.assign(particles_.size(), double(step));
    return vki_visualize(ctx, step, &stats);
  }

  vki::Particles particles_;
  std::vector<double> xyzr_, scalar_;
};

std::vector<uint8_t> pixels(const fs::path& path) {
  uint32_t w = 0, h = 0;
  return vki::read_png_rgba8(path.string(), w, h);
}

TEST_F(BackgroundWrite, WritesTheFilesASynchronousRunWrites) {
  const fs::path sync_dir = fresh_dir("sync"), background_dir = fresh_dir("background");
  for (const auto& [dir, background] : {std::pair{sync_dir, false}, {background_dir, true}}) {
    vki_context* ctx = open(dir, background);
    for (int64_t s = 0; s < 4; ++s) {
      vki_frame_stats stats;
      ASSERT_EQ(step(ctx, s, stats), VKI_OK) << vki_last_error();
      EXPECT_EQ(fs::path(stats.output), dir / ("frame_" + std::to_string(s) + ".png"));
      EXPECT_EQ(stats.validation_messages, 0u);
    }
    ASSERT_EQ(vki_finalize(ctx), VKI_OK) << vki_last_error();
  }
  for (int s = 0; s < 4; ++s) {
    const std::string name = "frame_" + std::to_string(s) + ".png";
    EXPECT_EQ(pixels(background_dir / name), pixels(sync_dir / name)) << name;
  }
  EXPECT_NE(pixels(sync_dir / "frame_0.png"), pixels(sync_dir / "frame_3.png"))
      << "the colours changed: frames must differ, or equality above proves nothing";
}

TEST_F(BackgroundWrite, AFailedWriteIsTheNextCallsIoError) {
  const fs::path dir = fresh_dir("failing");
  fs::create_directory(dir / "frame_1.png");  // step 1's file cannot be written
  vki_context* ctx = open(dir, true);
  vki_frame_stats stats;
  ASSERT_EQ(step(ctx, 0, stats), VKI_OK) << vki_last_error();
  ASSERT_EQ(step(ctx, 1, stats), VKI_OK) << "the write fails later, in the background";
  EXPECT_EQ(step(ctx, 2, stats), VKI_ERROR_IO);
  EXPECT_NE(std::string(vki_last_error()).find("frame_1.png"), std::string::npos)
      << vki_last_error();
  ASSERT_EQ(step(ctx, 3, stats), VKI_OK) << "the failure was reported once; " << vki_last_error();
  ASSERT_EQ(vki_finalize(ctx), VKI_OK) << vki_last_error();
  EXPECT_TRUE(fs::is_regular_file(dir / "frame_0.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "frame_3.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "frame_2.png"))
      << "step 2 reported step 1's failure but still handed its own frame over";

  // The last frame's failure is vki_finalize's, which releases the context all the same.
  const fs::path last = fresh_dir("failing_last");
  fs::create_directory(last / "frame_5.png");
  ctx = open(last, true);
  ASSERT_EQ(step(ctx, 5, stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(vki_finalize(ctx), VKI_ERROR_IO);
  EXPECT_NE(std::string(vki_last_error()).find("frame_5.png"), std::string::npos)
      << vki_last_error();
  EXPECT_EQ(vki_finalize(ctx), VKI_ERROR_INVALID_STATE) << "released even though the write failed";
  vki_context* next = open(fresh_dir("after_failure"), true);  // one live context at a time
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(vki_finalize(next), VKI_OK) << vki_last_error();
  size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(last)) ++entries;
  EXPECT_EQ(entries, 1u) << "no partial or temporary file beside the blocking directory";
}

}  // namespace
