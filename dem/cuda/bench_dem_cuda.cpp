// Steps per second of the CUDA DEM backend on the current device, one JSON line per particle
// count: the default scene (radius, contact model, gas jets) scaled up, its box widened so that
// the lattice is `layers` deep, with the same box and bed proportions as the default 20 000.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dem/cuda/cuda_simulation.hpp"
#include "dem/cuda/device_array.hpp"
#include "util/command_line.hpp"
#include "util/exit_status.hpp"

namespace vki::dem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

DemConfig scaled_scene(uint32_t particles, uint32_t layers) {
  DemConfig c;
  c.particle_count = particles;
  const double max_radius = c.radius * (1.0 + c.polydispersity);
  const double spacing = 2.1 * max_radius;  // as dem::jittered_lattice places them
  const double per_layer = std::ceil(static_cast<double>(particles) / layers);
  const double ny = std::ceil(std::sqrt(per_layer / 4.0)), nx = std::ceil(per_layer / ny);
  const double height = layers * spacing;
  // Default scene: x = 4 y, the bed is 3 lattice heights deep and the box 5.
  c.box = {(nx - 0.5) * spacing + 2.0 * max_radius, (ny - 0.5) * spacing + 2.0 * max_radius,
           5.0 * height};
  c.gas.bed_height = 3.0 * height;
  return c;
}

nlohmann::json measure(uint32_t particles, uint32_t layers, int warmup, int steps) {
  const DemConfig config = scaled_scene(particles, layers);
  const Clock::time_point setup = Clock::now();
  SingleRankDomain domain;
  CudaSimulation sim(config, domain);
  sim.advance(warmup);
  sim.synchronize();
  const double setup_seconds = seconds_since(setup);

  const Clock::time_point run = Clock::now();
  sim.advance(steps);
  sim.synchronize();
  const double run_seconds = seconds_since(run);

  // The in situ hand-off: positions and speed into device buffers, as the renderer would get.
  DeviceArray<float> xyzr(4 * sim.local_count()), speed(sim.local_count());
  constexpr int kExports = 20;
  const Clock::time_point exported = Clock::now();
  for (int e = 0; e < kExports; ++e)
    sim.write_render_particles(xyzr.data(), speed.data(), {0.0, 0.0, 0.0}, sim.stream());
  sim.synchronize();
  const double export_seconds = seconds_since(exported) / kExports;

  return {{"benchmark", "dem_cuda"},
          {"device", cuda_device_name()},
          {"particles", sim.local_count()},
          {"box_m", config.box},
          {"dt_s", sim.parameters().dt},
          {"steps", steps},
          {"steps_per_second", steps / run_seconds},
          {"ms_per_step", 1e3 * run_seconds / steps},
          {"particle_steps_per_second", particles * (steps / run_seconds)},
          {"render_export_ms", 1e3 * export_seconds},
          {"device_bytes", sim.device_bytes()},
          {"setup_seconds", setup_seconds}};
}

}  // namespace
}  // namespace vki::dem

int main(int argc, char** argv) {
  CLI::App app{"CUDA DEM backend: steps per second"};
  std::vector<uint32_t> counts = {1000000, 6000000};
  uint32_t layers = 40;
  int warmup = 20, steps = 200;
  app.add_option("--particles", counts, "Particle counts")->capture_default_str();
  app.add_option("--layers", layers, "Lattice layers of the initial bed")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--warmup", warmup, "Untimed steps first")->check(CLI::Range(0, 100000));
  app.add_option("--steps", steps, "Timed steps")->check(CLI::Range(1, 1000000));
  if (const std::optional<int> status = vki::parse_command_line(app, argc, argv)) return *status;
  return vki::run_reporting_errors("bench_dem_cuda", [&] {
    for (uint32_t count : counts) {
      std::printf("%s\n", vki::dem::measure(count, layers, warmup, steps).dump().c_str());
      std::fflush(stdout);
    }
    return 0;
  });
}
