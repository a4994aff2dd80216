// Where a frame's readback time goes: the GPU copy into pinned host memory (cached or not), the
// host copy out of it (one thread or all cores, into memory already touched or fresh), and the
// library's Buffer::read end to end. One JSON line per image size, medians of --repeat.
//   bench_readback [--mib 4,64,128] [--repeat 9] [--device auto|gpu|cpu|INDEX]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstring>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "util/clock.hpp"
#include "util/command_line.hpp"
#include "util/parallel.hpp"
#include "vk/buffer.hpp"
#include "vk/context.hpp"
#include "vk/timestamps.hpp"

namespace {

using vki::vk::Buffer;
using vki::vk::MemoryIntent;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median milliseconds of `repeat` calls of `body`, after one untimed call.
double time_ms(int repeat, const std::function<void()>& body) {
  body();
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) {
    vki::Clock::time_point start = vki::Clock::now();
    body();
    ms.push_back(vki::ms_since(start));
  }
  return median(ms);
}

// GPU timestamps of one device-to-host copy into `to` (median of `repeat`), or wall time where
// the queue has no timestamps.
double copy_ms(vki::vk::Context& context, const Buffer& from, const Buffer& to, int repeat) {
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) {
    vki::vk::Timestamps stamps(context, 2);
    vki::Clock::time_point start = vki::Clock::now();
    context.submit_and_wait([&](VkCommandBuffer cb) {
      stamps.reset(cb);
      stamps.write(cb, 0);
      VkBufferCopy region{0, 0, from.size()};
      vkCmdCopyBuffer(cb, from.handle(), to.handle(), 1, &region);
      stamps.write(cb, 1);
    });
    ms.push_back(stamps.elapsed_ms(0, 1).value_or(vki::ms_since(start)));
  }
  return median(ms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Readback: GPU copy, host copy and page faults of a frame, separately"};
  std::vector<uint64_t> mib{4, 64, 128};
  int repeat = 9;
  std::string device = "auto";
  app.add_option("--mib", mib, "Image sizes in MiB")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--repeat", repeat, "Timed repeats (after one warm-up)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--device", device, "auto | gpu | cpu | INDEX")->capture_default_str();
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  try {
    vki::vk::Context context({.device = device});
    for (uint64_t m : mib) {
      const size_t bytes = size_t{m} << 20;
      Buffer image(context, bytes, MemoryIntent::DeviceLocal);
      Buffer cached(context, bytes, MemoryIntent::Readback);
      Buffer coherent(context, bytes, MemoryIntent::Upload);  // the type uploads stage through
      std::vector<std::byte> touched(bytes, std::byte{1});
      const auto* pinned = static_cast<const std::byte*>(cached.mapped());
      const auto gbps = [&](double ms) { return bytes / (ms * 1e6); };
      nlohmann::json j = {{"device", context.info().name}, {"MiB", m}};
      j["gpu_copy_to_cached_ms"] = copy_ms(context, image, cached, repeat);
      j["gpu_copy_to_coherent_ms"] = copy_ms(context, image, coherent, repeat);
      j["host_copy_one_thread_ms"] =
          time_ms(repeat, [&] { std::memcpy(touched.data(), pinned, bytes); });
      j["host_copy_all_cores_ms"] =
          time_ms(repeat, [&] { vki::parallel_copy(touched.data(), pinned, bytes); });
      // "fresh": a new vector, zero-filled (where its pages fault in) and freed, as a frame
      // allocated per call is.
      j["host_copy_into_fresh_ms"] = time_ms(repeat, [&] {
        std::vector<std::byte> fresh(bytes);
        vki::parallel_copy(fresh.data(), pinned, bytes);
      });
      Buffer staging;
      j["buffer_read_reused_ms"] = time_ms(repeat, [&] { image.read(touched, staging); });
      j["buffer_read_fresh_ms"] = time_ms(repeat, [&] {
        std::vector<std::byte> fresh(bytes);
        image.read(fresh, staging);
      });
      for (const char* key : {"gpu_copy_to_cached_ms", "host_copy_all_cores_ms",
                              "buffer_read_reused_ms", "buffer_read_fresh_ms"})
        j[std::string(key, std::strlen(key) - 3) + "_GBps"] = gbps(j[key].get<double>());
      std::cout << j.dump() << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_readback: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
