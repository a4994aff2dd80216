// The C API's contract: every bad call returns its documented status with a message and never
// crashes; config files report unknown keys and bad values by name; attached particles in every
// layout and type render the same image, bit for bit, as the internal renderer; and float32
// positions report their rounding in the frame stats.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/generators.hpp"
#include "io/png_writer.hpp"
#include "render/compute_rasterizer.hpp"
#include "tests/support/test_context.hpp"
#include "vkinsitu/vkinsitu.h"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("vkinsitu_api_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Stores any int in an enum field, as a C caller can.
template <class Enum>
void store(Enum& field, int value) {
  std::memcpy(&field, &value, sizeof value);
}

vki_config small_config(const std::string& output = "") {
  vki_config c = vki_config_default();
  c.width = 48;
  c.height = 32;
  std::strcpy(c.output, output.c_str());
  return c;
}

#define EXPECT_STATUS(expected, call)                                                     \
  do {                                                                                    \
    vki_status status_ = (call);                                                          \
    EXPECT_EQ(status_, expected) << vki_status_name(status_) << ": " << vki_last_error(); \
    if (status_ != VKI_OK) {                                                              \
      EXPECT_STRNE(vki_last_error(), "");                                                 \
    }                                                                                     \
  } while (0)

TEST(CApi, BadCallsWithoutAContext) {
  vki_config c = small_config();
  vki_context* ctx = reinterpret_cast<vki_context*>(1);
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_initialize(nullptr, &ctx));
  EXPECT_EQ(ctx, nullptr) << "a failed initialize leaves no handle";
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_initialize(&c, nullptr));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_visualize(nullptr, 0, nullptr));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_finalize(nullptr));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(nullptr, nullptr));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_set_particle_count(nullptr, 1));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT,
                vki_visualize(reinterpret_cast<vki_context*>(12345), 0, nullptr));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_config_load(nullptr, &c));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_config_load("x.json", nullptr));
  EXPECT_STREQ(vki_status_name(static_cast<vki_status>(99)), "unknown status");
}

TEST(CApi, BadConfigValuesAreNamed) {
  struct Case {
    const char* key;
    void (*spoil)(vki_config&);
  };
  const Case cases[] = {
      {"image_size", [](vki_config& c) { c.width = 0; }},
      {"image_size", [](vki_config& c) { c.height = 70000; }},
      {"fov", [](vki_config& c) { c.fov_deg = 180; }},
      {"view", [](vki_config& c) { store(c.view, 9); }},
      {"camera",
       [](vki_config& c) {
         c.view = VKI_VIEW_CAMERA;  // eye at the target
       }},
      {"shading", [](vki_config& c) { store(c.shading, -1); }},
      {"color_by", [](vki_config& c) { store(c.color_by, 4); }},
      {"scalar_range", [](vki_config& c) { c.fixed_scalar_range = 1, c.scalar_range[0] = 2; }},
      {"strategy", [](vki_config& c) { store(c.strategy, 5); }},
      {"codec", [](vki_config& c) { store(c.codec, 3); }},
      {"pipeline", [](vki_config& c) { store(c.pipeline, 7); }},
      {"output", [](vki_config& c) { std::strcpy(c.output, "frame_{stp}.png"); }},
      {"output", [](vki_config& c) { std::strcpy(c.output, "frame.jpg"); }},
      {"output", [](vki_config& c) { std::strcpy(c.output, "/no/such/dir/f.png"); }},
      {"output", [](vki_config& c) { std::memset(c.output, 'a', sizeof c.output); }},
      {"every", [](vki_config& c) { c.every = 0; }},
      {"device", [](vki_config& c) { c.device[0] = 0; }},
  };
  for (const Case& k : cases) {
    vki_config c = small_config();
    k.spoil(c);
    vki_context* ctx = nullptr;
    EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_initialize(&c, &ctx));
    EXPECT_NE(std::string(vki_last_error()).find(std::string("'") + k.key + "'"), std::string::npos)
        << k.key << ": " << vki_last_error();
    EXPECT_EQ(ctx, nullptr);
  }
  // GGG combines with CUDA: it opens where a CUDA device is, and is otherwise refused as
  // unsupported, saying so (tests/demo's 3-rank test compares its images with gcg's).
  vki_config c = small_config();
  c.pipeline = VKI_PIPELINE_GGG;
  vki_context* ctx = nullptr;
  const vki_status status = vki_initialize(&c, &ctx);
  if (status == VKI_OK) {
    ASSERT_NE(ctx, nullptr);
    EXPECT_STATUS(VKI_OK, vki_finalize(ctx));
    return;
  }
  EXPECT_EQ(status, VKI_ERROR_UNSUPPORTED) << vki_last_error();
  EXPECT_NE(std::string(vki_last_error()).find("'pipeline' ggg"), std::string::npos)
      << vki_last_error();
  EXPECT_EQ(ctx, nullptr);
}

class Session : public ::testing::Test {
 protected:
  void SetUp() override {
    vki_config c = small_config(scratch("frame_{step:03}.png").string());
    c.validation = 1;
    ASSERT_EQ(vki_initialize(&c, &ctx_), VKI_OK) << vki_last_error();
  }
  void TearDown() override {
    if (ctx_) {
      EXPECT_EQ(vki_finalize(ctx_), VKI_OK) << vki_last_error();
    }
  }
  vki_context* ctx_ = nullptr;
};

TEST_F(Session, CallsOutOfOrderAndBadArguments) {
  vki_config c = small_config();
  vki_context* second = nullptr;
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_initialize(&c, &second));
  EXPECT_EQ(second, nullptr);
  vki_frame_stats stats;
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_visualize(ctx_, 0, &stats));  // nothing attached
  EXPECT_NE(std::string(vki_last_error()).find("no particles attached"), std::string::npos);

  std::vector<float> xyz = {0.f, 0.f, 0.f, 1.f, 1.f, 1.f};
  vki_particle_arrays a{};
  a.count = 2;
  a.xyz = {xyz.data(), VKI_FLOAT32, 0};
  a.constant_radius = 0.3;
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, nullptr));
  vki_particle_arrays bad = a;
  bad.xyz.data = nullptr;
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  store(bad.xyz.type, 3);
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  bad.xyz.stride = 4;  // smaller than one xyz entry
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  bad.constant_radius = 0;
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  bad.x = bad.xyz;
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  store(bad.memory, 5);
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_attach_particles(ctx_, &bad));
  bad = a;
  bad.memory = VKI_MEMORY_CUDA;
  {  // No CUDA (build or device), or a CUDA device: these host arrays are not device memory.
    const vki_status status = vki_attach_particles(ctx_, &bad);
    EXPECT_TRUE(status == VKI_ERROR_UNSUPPORTED || status == VKI_ERROR_INVALID_ARGUMENT)
        << vki_status_name(status) << ": " << vki_last_error();
  }
  // The failed attach is remembered: visualize says why nothing is attached.
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_visualize(ctx_, 0, &stats));
  EXPECT_NE(std::string(vki_last_error()).find("CUDA"), std::string::npos) << vki_last_error();

  vki_particle_buffers b;
  EXPECT_STATUS(
      VKI_ERROR_INVALID_ARGUMENT,
      vki_allocate_particles(ctx_, 0, VKI_FLOAT32, VKI_LAYOUT_SOA, VKI_MEMORY_HOST, 0, &b));
  EXPECT_STATUS(
      VKI_ERROR_INVALID_ARGUMENT,
      vki_allocate_particles(ctx_, 4, VKI_TYPE_NONE, VKI_LAYOUT_SOA, VKI_MEMORY_HOST, 0, &b));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT,
                vki_allocate_particles(ctx_, 4, VKI_FLOAT32, static_cast<vki_layout>(2),
                                       VKI_MEMORY_HOST, 0, &b));
  EXPECT_STATUS(
      VKI_ERROR_INVALID_ARGUMENT,
      vki_allocate_particles(ctx_, 4, VKI_FLOAT32, VKI_LAYOUT_SOA, VKI_MEMORY_HOST, 0, nullptr));
  EXPECT_STATUS(VKI_ERROR_UNSUPPORTED, vki_allocate_particles(ctx_, 4, VKI_FLOAT32, VKI_LAYOUT_SOA,
                                                              VKI_MEMORY_CUDA, 0, &b));

  EXPECT_STATUS(VKI_OK, vki_attach_particles(ctx_, &a));
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_visualize(ctx_, -1, &stats));
  EXPECT_STATUS(VKI_OK, vki_visualize(ctx_, 3, &stats));
  EXPECT_EQ(stats.rendered, 1);
  EXPECT_EQ(stats.particles_input, 2u);
  EXPECT_TRUE(fs::exists(stats.output)) << stats.output;
  EXPECT_EQ(fs::path(stats.output).filename(), "frame_003.png");
  EXPECT_STREQ(vki_last_error(), "") << "success clears the last error";

  // Use after finalize: a documented error, also for a handle whose memory is gone.
  ASSERT_EQ(vki_finalize(ctx_), VKI_OK);
  vki_context* finalized = ctx_;
  ctx_ = nullptr;
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_visualize(finalized, 6, &stats));
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_attach_particles(finalized, &a));
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_set_particle_count(finalized, 1));
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_finalize(finalized));
}

TEST_F(Session, EveryNthStepAndAllocatedBuffers) {
  vki_particle_buffers b;
  ASSERT_EQ(vki_allocate_particles(ctx_, 3, VKI_FLOAT64, VKI_LAYOUT_AOS, VKI_MEMORY_HOST, 1, &b),
            VKI_OK)
      << vki_last_error();
  EXPECT_EQ(b.stride, 5 * sizeof(double));
  for (int i = 0; i < 3; ++i) {
    auto at = [&](void* base) {
      return reinterpret_cast<double*>(static_cast<char*>(base) + i * b.stride);
    };
    *at(b.x) = i, *at(b.y) = 0, *at(b.z) = 0, *at(b.radius) = 0.4, *at(b.scalar) = i;
  }
  *reinterpret_cast<double*>(static_cast<char*>(b.radius) + 2 * b.stride) = NAN;  // skipped
  vki_frame_stats stats;
  ASSERT_EQ(vki_visualize(ctx_, 1, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.rendered, 1) << "every is 1 by default";
  EXPECT_EQ(stats.particles_input, 3u);
  EXPECT_EQ(stats.particles_skipped, 1u);
  EXPECT_EQ(stats.particles_in_view, 2u);

  // A rank whose particles migrate reads fewer (or none) of its buffers; never more.
  ASSERT_EQ(vki_set_particle_count(ctx_, 2), VKI_OK) << vki_last_error();
  ASSERT_EQ(vki_visualize(ctx_, 2, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, 2u);
  EXPECT_EQ(stats.particles_skipped, 0u) << "the NaN radius is the third particle's";
  EXPECT_STATUS(VKI_ERROR_INVALID_ARGUMENT, vki_set_particle_count(ctx_, 4));
  EXPECT_NE(std::string(vki_last_error()).find("hold 3"), std::string::npos) << vki_last_error();
  ASSERT_EQ(vki_visualize(ctx_, 3, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, 2u) << "a refused count leaves the count as it was";
  ASSERT_EQ(vki_set_particle_count(ctx_, 0), VKI_OK) << vki_last_error();
  ASSERT_EQ(vki_visualize(ctx_, 4, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, 0u);
  ASSERT_EQ(vki_set_particle_count(ctx_, 3), VKI_OK) << vki_last_error();
  ASSERT_EQ(vki_visualize(ctx_, 5, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.particles_input, 3u);

  // Attached arrays carry their own count.
  std::vector<float> xyz = {0.f, 0.f, 0.f};
  vki_particle_arrays a{};
  a.count = 1;
  a.xyz = {xyz.data(), VKI_FLOAT32, 0};
  a.constant_radius = 0.3;
  ASSERT_EQ(vki_attach_particles(ctx_, &a), VKI_OK) << vki_last_error();
  EXPECT_STATUS(VKI_ERROR_INVALID_STATE, vki_set_particle_count(ctx_, 1));
  EXPECT_NE(std::string(vki_last_error()).find("no allocated particles"), std::string::npos)
      << vki_last_error();
}

TEST(CApiEvery, RendersOnlyEveryNthStep) {
  vki_config c = small_config();  // no output file: render and composite only
  c.every = 3;
  vki_context* ctx = nullptr;
  ASSERT_EQ(vki_initialize(&c, &ctx), VKI_OK) << vki_last_error();
  const double xyzr[4] = {0, 0, 0, 1};
  vki_particle_arrays a{};
  a.count = 1;
  a.xyz = {xyzr, VKI_FLOAT64, 4 * sizeof(double)};
  a.radius = {xyzr + 3, VKI_FLOAT64, 4 * sizeof(double)};
  ASSERT_EQ(vki_attach_particles(ctx, &a), VKI_OK) << vki_last_error();
  std::string rendered;
  for (int64_t step = 0; step <= 6; ++step) {
    vki_frame_stats stats;
    ASSERT_EQ(vki_visualize(ctx, step, &stats), VKI_OK) << vki_last_error();
    if (stats.rendered) rendered += std::to_string(step);
    EXPECT_STREQ(stats.output, "");
  }
  EXPECT_EQ(rendered, "036");
  EXPECT_EQ(vki_finalize(ctx), VKI_OK);
}

// Bit-identity: the API's image of attached arrays (AoS and SoA, float32 and float64, strided)
// equals ComputeRasterizer::render of the same particles.
TEST(CApiImage, AttachedArraysRenderLikeTheInternalRenderer) {
  vki::Particles p = vki::random_particles(300, 5);
  for (vki::Sphere& s : p.spheres)  // exactly representable in float32, so every type agrees
    s = {float(s.x), float(s.y), float(s.z), float(s.radius)};
  for (double& s : p.scalar) s = float(s);
  vki::FrameRequest request;
  request.width = 64;
  request.height = 48;
  request.camera = vki::fit_view(vki::View::Iso, vki::particle_bounds(p), 64, 48);
  request.style.color_by = vki::ColorBy::Scalar;
  vki::Frame expected = vki::ComputeRasterizer(vki::test::context()).render(p, request);
  ASSERT_GT(expected.counts.in_view(), 100u) << "the scene must show particles to test anything";

  const size_t n = p.size();
  std::vector<float> aos_f(n * 5);   // x y z r s per particle
  std::vector<double> soa_d(n * 5);  // x[], y[], z[], r[], s[]
  for (size_t i = 0; i < n; ++i) {
    const double v[5] = {p.spheres[i].x, p.spheres[i].y, p.spheres[i].z, p.spheres[i].radius,
                         p.scalar[i]};
    for (int c = 0; c < 5; ++c) aos_f[i * 5 + c] = float(v[c]), soa_d[c * n + i] = v[c];
  }
  vki_particle_arrays aos{};
  aos.count = n;
  aos.xyz = {aos_f.data(), VKI_FLOAT32, 5 * sizeof(float)};
  aos.radius = {aos_f.data() + 3, VKI_FLOAT32, 5 * sizeof(float)};
  aos.scalar = {aos_f.data() + 4, VKI_FLOAT32, 5 * sizeof(float)};
  vki_particle_arrays soa{};
  soa.count = n;
  soa.x = {soa_d.data(), VKI_FLOAT64, 0};
  soa.y = {soa_d.data() + n, VKI_FLOAT64, 0};
  soa.z = {soa_d.data() + 2 * n, VKI_FLOAT64, sizeof(double)};
  soa.radius = {soa_d.data() + 3 * n, VKI_FLOAT64, 0};
  soa.scalar = {soa_d.data() + 4 * n, VKI_FLOAT64, 0};
  vki_particle_arrays aos_strided_soa = aos;  // x, y, z as three strided views of the AoS
  aos_strided_soa.xyz = {};
  aos_strided_soa.x = {aos_f.data(), VKI_FLOAT32, 5 * sizeof(float)};
  aos_strided_soa.y = {aos_f.data() + 1, VKI_FLOAT32, 5 * sizeof(float)};
  aos_strided_soa.z = {aos_f.data() + 2, VKI_FLOAT32, 5 * sizeof(float)};

  vki_config c = small_config(scratch("same_{step}.png").string());
  c.width = 64;
  c.height = 48;
  c.validation = 1;
  vki_context* ctx = nullptr;
  ASSERT_EQ(vki_initialize(&c, &ctx), VKI_OK) << vki_last_error();
  int step = 0;
  for (const vki_particle_arrays* arrays : {&aos, &soa, &aos_strided_soa}) {
    ASSERT_EQ(vki_attach_particles(ctx, arrays), VKI_OK) << vki_last_error();
    vki_frame_stats stats;
    ASSERT_EQ(vki_visualize(ctx, step++, &stats), VKI_OK) << vki_last_error();
    EXPECT_EQ(stats.validation_messages, 0u);
    uint32_t w = 0, h = 0;
    std::vector<uint8_t> rgba = vki::read_png_rgba8(stats.output, w, h);
    ASSERT_EQ(w, 64u);
    ASSERT_EQ(h, 48u);
    EXPECT_EQ(std::memcmp(rgba.data(), expected.rgba.data(), rgba.size()), 0)
        << "arrays " << step - 1 << " differ from the internal render";
  }
  EXPECT_EQ(vki_finalize(ctx), VKI_OK);
}

// Float32 host arrays report their rounding (docs/api.md, "Precision"); float64 ones report none.
TEST(CApiFloat32, StatsReportTheRoundingOfFloat32Positions) {
  vki_config c = small_config();
  c.validation = 1;
  vki_context* ctx = nullptr;
  ASSERT_EQ(vki_initialize(&c, &ctx), VKI_OK) << vki_last_error();
  constexpr int n = 20;
  const auto attach = [&](const void* xyz, vki_type type) {
    vki_particle_arrays a{};
    a.count = n;
    a.xyz = {xyz, type, 0};
    a.constant_radius = 0.5;
    ASSERT_EQ(vki_attach_particles(ctx, &a), VKI_OK) << vki_last_error();
  };
  std::vector<float> far32(3 * n, 0.f), near32(3 * n, 0.f);
  std::vector<double> far64(3 * n, 0.0);
  for (int i = 0; i < n; ++i)
    far32[3 * i] = float(1e6 + i), far64[3 * i] = 1e6 + i, near32[3 * i] = float(0.1 * i);
  vki_frame_stats stats;

  // Up to 1e6 + 19, inside [2^19, 2^20): float32 values 1/16 apart, 1/8 of the radius.
  attach(far32.data(), VKI_FLOAT32);
  ASSERT_EQ(vki_visualize(ctx, 0, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.float32_position_step, 0.0625);
  EXPECT_EQ(stats.float32_step_per_radius, 0.125);
  // The same positions as float64: nothing was rounded.
  attach(far64.data(), VKI_FLOAT64);
  ASSERT_EQ(vki_visualize(ctx, 1, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.float32_position_step, 0);
  EXPECT_EQ(stats.float32_step_per_radius, 0);
  // float32 near the origin (at most 1.9, so 2^-23 apart): reported, and negligible.
  attach(near32.data(), VKI_FLOAT32);
  ASSERT_EQ(vki_visualize(ctx, 2, &stats), VKI_OK) << vki_last_error();
  EXPECT_EQ(stats.float32_position_step, std::ldexp(1.0, -23));
  EXPECT_EQ(stats.float32_step_per_radius, std::ldexp(1.0, -22));
  EXPECT_EQ(stats.validation_messages, 0u);
  EXPECT_EQ(vki_finalize(ctx), VKI_OK);
}

void write_file(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CApiConfigFile, LoadsEveryKey) {
  const fs::path path = scratch("good.json");
  write_file(path, R"({"image_size": [320, 200], "camera": {"eye": [3, 0, 1], "target": [0, 0, 0]},
    "fov": 30, "shading": "lambert", "color_by": "id", "color": [1, 2, 3],
    "background": [4, 5, 6], "scalar_range": [0, 2], "strategy": "binary-swap",
    "codec": "sparse", "pipeline": "gcc", "output": "f_{step:05}.png", "every": 7,
    "device": "cpu", "validation": true, "write_in_background": true})");
  vki_config c = vki_config_default();
  ASSERT_EQ(vki_config_load(path.c_str(), &c), VKI_OK) << vki_last_error();
  EXPECT_EQ(c.width, 320u);
  EXPECT_EQ(c.height, 200u);
  EXPECT_EQ(c.view, VKI_VIEW_CAMERA);
  EXPECT_EQ(c.camera_eye[0], 3);
  EXPECT_EQ(c.camera_up[2], 1) << "up defaults to +z";
  EXPECT_EQ(c.fov_deg, 30);
  EXPECT_EQ(c.shading, VKI_SHADING_LAMBERT);
  EXPECT_EQ(c.color_by, VKI_COLOR_ID);
  EXPECT_EQ(c.color[2], 3);
  EXPECT_EQ(c.background[0], 4);
  EXPECT_EQ(c.fixed_scalar_range, 1);
  EXPECT_EQ(c.scalar_range[1], 2);
  EXPECT_EQ(c.strategy, VKI_STRATEGY_BINARY_SWAP);
  EXPECT_EQ(c.codec, VKI_CODEC_SPARSE);
  EXPECT_EQ(c.pipeline, VKI_PIPELINE_GCC);
  EXPECT_STREQ(c.output, "f_{step:05}.png");
  EXPECT_EQ(c.every, 7u);
  EXPECT_STREQ(c.device, "cpu");
  EXPECT_EQ(c.validation, 1);
  EXPECT_EQ(c.write_in_background, 1);
}

TEST(CApiConfigFile, ErrorsNameTheFileAndKey) {
  struct Case {
    const char* json;
    vki_status status;
    const char* message;
  };
  const Case cases[] = {
      {R"({"imge_size": [1, 1]})", VKI_ERROR_INVALID_ARGUMENT, "unknown key 'imge_size'"},
      {R"({"codec": "zip"})", VKI_ERROR_INVALID_ARGUMENT,
       "'codec' must be one of exact|sparse|compact"},
      {R"({"every": 0})", VKI_ERROR_INVALID_ARGUMENT, "'every'"},
      {R"({"every": 2.5})", VKI_ERROR_INVALID_ARGUMENT, "'every' must be a positive integer"},
      {R"({"image_size": [10]})", VKI_ERROR_INVALID_ARGUMENT, "'image_size'"},
      {R"({"color": [1, 2, 300]})", VKI_ERROR_INVALID_ARGUMENT, "'color'"},
      {R"({"camera": {"eye": [1, 1, 1]}})", VKI_ERROR_INVALID_ARGUMENT, "'camera'"},
      {R"({"camera": {"eye": [1,1,1], "target": [0,0,0], "fov": 3}})", VKI_ERROR_INVALID_ARGUMENT,
       "unknown key 'camera.fov'"},
      {R"({"view": "top", "camera": {"eye": [1,1,1], "target": [0,0,0]}})",
       VKI_ERROR_INVALID_ARGUMENT, "alternatives"},
      {R"({"validation": 1})", VKI_ERROR_INVALID_ARGUMENT, "'validation'"},
      {R"({"write_in_background": "yes"})", VKI_ERROR_INVALID_ARGUMENT, "'write_in_background'"},
      {R"({"output": "a_{frame}.png"})", VKI_ERROR_INVALID_ARGUMENT, "'output'"},
      {R"({"pipeline": "gg"})", VKI_ERROR_INVALID_ARGUMENT, "'pipeline' must be one of"},
      {R"({"every": )", VKI_ERROR_INVALID_ARGUMENT, "not valid JSON"},
      {R"([1, 2])", VKI_ERROR_INVALID_ARGUMENT, "top level"},
  };
  const fs::path path = scratch("config.json");
  for (const Case& k : cases) {
    write_file(path, k.json);
    vki_config c = vki_config_default();
    c.every = 42;
    EXPECT_STATUS(k.status, vki_config_load(path.c_str(), &c));
    const std::string message = vki_last_error();
    EXPECT_NE(message.find(path.string() + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(k.message), std::string::npos) << k.json << " -> " << message;
    EXPECT_EQ(c.every, 42u) << "the config is unchanged on error";
  }
  vki_config c;
  EXPECT_STATUS(VKI_ERROR_IO, vki_config_load(scratch("missing.json").c_str(), &c));
}

}  // namespace
