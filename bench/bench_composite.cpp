// Compositing benchmark, all on one device with P virtual ranks (local transport):
//   --mode sweep       strategy x codec x P x resolution x combine (cpu, vulkan, and cuda in
//                      CUDA builds): median composite ms and bytes sent, on key images rendered
//                      from a scene split in slabs;
//   --mode throughput  the Vulkan combine pass alone (read 2 keys, write 1 per pixel) against a
//                      buffer copy measured in the same run (the device's practical bandwidth);
//   --mode wire        bytes each codec puts on the wire for the sample scene from 8 views.
// Prints one JSON object per line, with the device named. No assertions: see docs/performance.md.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "composite/local_transport.hpp"
#include "composite/partition.hpp"
#include "composite/sort_last.hpp"
#include "composite/vulkan_key_image.hpp"
#include "io/particle_source.hpp"
#include "util/command_line.hpp"
#include "util/exit_status.hpp"
#include "util/parse.hpp"
#include "vk/timestamps.hpp"
#ifdef VKINSITU_HAVE_CUDA
#include "cuda_interop/cuda_compositor.hpp"
#endif

namespace {

using namespace vki;
using namespace vki::composite;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

FrameRequest request_for(const Particles& all, Extent size, View view) {
  FrameRequest r;
  r.width = size.width;
  r.height = size.height;
  r.camera = fit_view(view, particle_bounds(all), size.width, size.height);
  r.style.color_by = ColorBy::Scalar;
  r.style.scalar_range = scalar_range(r.style, all);
  return r;
}

// Each virtual rank's colour keys for its slab of `all`.
std::vector<std::vector<uint64_t>> render_ranks(vk::Context& context, const Particles& all,
                                                const FrameRequest& request, int ranks) {
  std::vector<std::vector<uint64_t>> images;
  ComputeRasterizer rasterizer(context);
  for (int r = 0; r < ranks; ++r) {
    Frame frame;
    rasterizer.upload(take_share(all, Partition::SlabX, r, ranks), request, frame);
    rasterizer.render_keys(request, Payload::Color, frame);
    images.emplace_back(uint64_t{request.width} * request.height);
    rasterizer.key_buffer().read(std::as_writable_bytes(std::span(images.back())));
  }
  return images;
}

struct Sweep {
  std::vector<Extent> sizes;
  std::vector<int> rank_counts;
  std::vector<Strategy> strategies;
  std::vector<Codec> codecs;
  std::vector<std::string> combines;  // cpu | vulkan | cuda
  int repeat = 5;
};

// Rank `rank`'s composite of its keys with the combine named `combine`, working in `workspace`
// (kept from one repetition to the next, as a rank keeps it from frame to frame).
CompositeStats composite_rank(vk::Context& context, Transport& t, const std::string& combine,
                              const KeyCompositor& cuda, const std::vector<uint64_t>& keys,
                              vk::Buffer& device_keys, Extent size, const CompositeOptions& options,
                              SortLastWorkspace& workspace) {
  if (combine == "cpu") {
    CpuKeyImage image(size.width, size.height, keys);
    t.all_gather("start");  // time the composite, not the set-up
    return run_composite(t, image, options, workspace.messages);
  }
  device_keys.upload(std::as_bytes(std::span(keys)));
  if (combine == "cuda") {
    t.all_gather("start");
    return cuda.run(t, device_keys, size.width, size.height, options, workspace.messages, false);
  }
  VulkanKeyImage image(context, device_keys, size.width, size.height, workspace.vulkan);
  t.all_gather("start");
  return run_composite(t, image, options, workspace.messages);
}

void sweep(vk::Context& context, const Particles& all, const Sweep& plan) {
  KeyCompositor cuda;
#ifdef VKINSITU_HAVE_CUDA
  cuda = cuda::cuda_compositor(context);
#endif
  for (const std::string& combine : plan.combines)
    VKI_REQUIRE(combine == "cpu" || combine == "vulkan" || (combine == "cuda" && cuda.run),
                UsageError,
                "--combines " << combine << ": expected cpu, vulkan or (in CUDA builds) cuda");
  const int repeat = plan.repeat;
  for (Extent size : plan.sizes) {
    FrameRequest request = request_for(all, size, View::Iso);
    for (int ranks : plan.rank_counts) {
      std::vector<std::vector<uint64_t>> images = render_ranks(context, all, request, ranks);
      std::vector<vk::Buffer> device_keys;
      for (int r = 0; r < ranks; ++r)
        device_keys.emplace_back(context, images[r].size() * 8, vk::MemoryIntent::DeviceLocal);
      for (Strategy strategy : plan.strategies) {
        for (Codec codec : plan.codecs) {
          for (const std::string& combine : plan.combines) {
            std::vector<double> ms;
            uint64_t bytes = 0;
            std::vector<SortLastWorkspace> workspaces(ranks);
            for (int i = 0; i < repeat; ++i) {
              std::vector<double> rank_ms(ranks);
              std::vector<uint64_t> rank_bytes(ranks);
              run_local_ranks(ranks, [&](Transport& t) {
                CompositeOptions options;
                options.strategy = strategy;
                options.codec = codec;
                CompositeStats stats =
                    composite_rank(context, t, combine, cuda, images[t.rank()],
                                   device_keys[t.rank()], size, options, workspaces[t.rank()]);
                rank_ms[t.rank()] = stats.total_ms;
                rank_bytes[t.rank()] = stats.bytes_sent();
              });
              ms.push_back(*std::max_element(rank_ms.begin(), rank_ms.end()));
              bytes = *std::max_element(rank_bytes.begin(), rank_bytes.end());
            }
            nlohmann::json row = {{"device", context.info().name},
                                  {"width", size.width},
                                  {"height", size.height},
                                  {"ranks", ranks},
                                  {"strategy", strategy_name(strategy)},
                                  {"codec", codec_name(codec)},
                                  {"combine", combine},
                                  {"first_ms", ms.front()},  // workspaces allocated here
                                  {"median_ms", median(ms)},
                                  {"max_bytes_sent_per_rank", bytes}};
            std::printf("%s\n", row.dump().c_str());
            std::fflush(stdout);
          }
        }
      }
    }
  }
}

void throughput(vk::Context& context, uint64_t pixels, int repeat) {
  vk::Buffer a(context, pixels * 8, vk::MemoryIntent::DeviceLocal);
  vk::Buffer b(context, pixels * 8, vk::MemoryIntent::DeviceLocal);
  vk::Timestamps timestamps(context, 4);
  std::vector<double> combine_ms, copy_ms;
  for (int i = 0; i < repeat + 1; ++i) {
    context.submit_and_wait([&](VkCommandBuffer cb) {
      vkCmdFillBuffer(cb, a.handle(), 0, VK_WHOLE_SIZE, 0x3f800000u);
      vkCmdFillBuffer(cb, b.handle(), 0, VK_WHOLE_SIZE, 0x3f000000u);
      vk::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                      VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
      timestamps.reset(cb);
      timestamps.write(cb, 0);
      record_combine(context, cb, a.address(), b.address(), static_cast<uint32_t>(pixels));
      timestamps.write(cb, 1);
      vk::barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
      timestamps.write(cb, 2);
      VkBufferCopy region{0, 0, pixels * 8};
      vkCmdCopyBuffer(cb, b.handle(), a.handle(), 1, &region);
      timestamps.write(cb, 3);
    });
    if (i == 0) continue;  // warm-up
    combine_ms.push_back(timestamps.elapsed_ms(0, 1).value_or(0));
    copy_ms.push_back(timestamps.elapsed_ms(2, 3).value_or(0));
  }
  double combine_gbs = pixels * 24.0 / (median(combine_ms) * 1e6);  // read 2 keys, write 1
  double copy_gbs = pixels * 16.0 / (median(copy_ms) * 1e6);        // read 1, write 1
  nlohmann::json row = {{"device", context.info().name},
                        {"pixels", pixels},
                        {"combine_ms", median(combine_ms)},
                        {"combine_GBps", combine_gbs},
                        {"copy_ms", median(copy_ms)},
                        {"copy_GBps", copy_gbs},
                        {"combine_fraction_of_copy_bandwidth", combine_gbs / copy_gbs}};
  std::printf("%s\n", row.dump().c_str());
}

void wire(vk::Context& context, const Particles& all, Extent size, int ranks) {
  const View views[] = {View::Iso, View::Front, View::Top, View::Side};
  for (int v = 0; v < 8; ++v) {
    FrameRequest request = request_for(all, size, views[v % 4]);
    if (v >= 4) {  // the same views from twice as close: particles cover more of the image
      request.camera.eye =
          request.camera.target + 0.5 * (request.camera.eye - request.camera.target);
    }
    std::vector<std::vector<uint64_t>> images = render_ranks(context, all, request, ranks);
    nlohmann::json row = {{"device", context.info().name},
                          {"view", v},
                          {"ranks", ranks},
                          {"width", size.width},
                          {"height", size.height}};
    for (Codec codec : {Codec::Exact, Codec::Sparse, Codec::Compact}) {
      uint64_t total = 0;
      run_local_ranks(ranks, [&](Transport& t) {
        CpuKeyImage image(size.width, size.height, images[t.rank()]);
        CompositeOptions options;
        options.strategy = Strategy::BinarySwap;
        options.codec = codec;
        CompositeBuffers buffers;
        CompositeStats stats = run_composite(t, image, options, buffers);
        static std::mutex mutex;
        std::lock_guard lock(mutex);
        total += stats.bytes_sent();
      });
      row[std::string("bytes_") + codec_name(codec)] = total;
    }
    std::printf("%s\n", row.dump().c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Compositing benchmark (P virtual ranks on one device)"};
  std::string mode = "sweep", spec = "random:1000000", device = "auto";
  std::vector<std::string> sizes = {"1024x1024", "2048x1024", "4096x4096", "8192x2048"};
  std::vector<int> rank_counts = {2, 4, 8};
  std::vector<std::string> strategies = {"direct-send", "binary-tree", "binary-swap", "radix-k"};
  std::vector<std::string> codecs = {"exact", "sparse", "compact"};
  std::vector<std::string> combines = {"cpu", "vulkan"};
  int repeat = 5;
  uint64_t pixels = 64ull << 20;
  app.add_option("--mode", mode, "sweep | throughput | wire")->capture_default_str();
  app.add_option("--particles", spec, "Scene for sweep")->capture_default_str();
  app.add_option("--sizes", sizes, "Resolutions for sweep")->capture_default_str();
  app.add_option("--ranks", rank_counts, "Virtual rank counts for sweep")->capture_default_str();
  app.add_option("--strategies", strategies, "Strategies for sweep")->capture_default_str();
  app.add_option("--codecs", codecs, "Codecs for sweep")->capture_default_str();
  app.add_option("--combines", combines, "Combines for sweep: cpu, vulkan, cuda (CUDA builds)")
      ->capture_default_str();
  app.add_option("--repeat", repeat, "Timed repetitions")->check(CLI::Range(1, 1000));
  app.add_option("--pixels", pixels, "Keys for throughput")->capture_default_str();
  app.add_option("--device", device, "auto | gpu | cpu | INDEX")->capture_default_str();
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  return vki::run_reporting_errors("bench_composite", [&] {
    vk::Context context(vk::ContextOptions{device});
    if (mode == "throughput") {
      throughput(context, pixels, repeat);
    } else if (mode == "wire") {
      wire(context, load_particles("sample"), {1024, 1024}, 8);
    } else if (mode == "sweep") {
      Sweep plan;
      plan.rank_counts = rank_counts;
      plan.combines = combines;
      plan.repeat = repeat;
      for (const auto& s : sizes) plan.sizes.push_back(parse_extent(s, "--sizes"));
      for (const auto& s : strategies) plan.strategies.push_back(parse_strategy(s));
      for (const auto& c : codecs) plan.codecs.push_back(parse_codec(c));
      sweep(context, load_particles(spec), plan);
    } else {
      throw UsageError("--mode: expected sweep, throughput or wire, got '" + mode + "'");
    }
    return 0;
  });
}
