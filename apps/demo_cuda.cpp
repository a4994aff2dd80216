#include "apps/demo_cuda.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include "cuda_interop/vulkan_device.hpp"
#include "dem/cuda/cuda_simulation.hpp"
#include "util/clock.hpp"

namespace vki::apps {

bool cuda_machine() { return cuda::cuda_device_count() > 0; }

std::string cuda_vulkan_device(const std::string& requested, int cuda_device) {
  return requested == "auto" ? cuda::vulkan_device_request(cuda_device) : requested;
}

void run_cuda_bed(const DemoPlan& plan, DemoRanks& ranks, vkinsitu::Context& context,
                  DemoVisualizer& visualizer, DemoProgress& progress, DemoReport& report) {
  dem::Domain& domain = ranks.domain();
  // Device memory may run out on some ranks of a shared GPU only.
  std::optional<dem::CudaSimulation> made;
  ranks.agree("setting up the CUDA DEM", attempt(ranks, [&] { made.emplace(plan.dem, domain); }),
              "");
  dem::CudaSimulation& simulation = *made;
  // On several ranks particles migrate: the buffers have room for half as many again as the
  // rank starts with, the frame says how many it holds, and a rank that outgrows them
  // allocates anew (rarely: the bed keeps its slabs roughly even).
  const auto room_for = [&](std::size_t count) {
    return std::max<std::size_t>(1, domain.size() == 1 ? count : count + count / 2);
  };
  std::size_t room = room_for(simulation.local_count());
  vki_particle_buffers buffers =
      context.allocate(room, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, /*with_scalar=*/true);
  // Positions are absolute (the API's origin is 0): the bed sits near the origin, well inside
  // float32's precision.
  const auto frame = [&](uint64_t step) {
    const Clock::time_point start = Clock::now();
    // This rank's own part of the frame (the allocation may fail on one rank of a shared GPU);
    // visualize_written is collective and agrees on its errors.
    step_or_stop_all(ranks, [&] {
      if (simulation.local_count() > room) {
        room = room_for(simulation.local_count());
        buffers = context.allocate(room, VKI_FLOAT32, VKI_LAYOUT_AOS, VKI_MEMORY_CUDA, true);
      }
      context.set_particle_count(simulation.local_count());
      simulation.write_render_particles(static_cast<float*>(buffers.x),
                                        static_cast<float*>(buffers.scalar), {0.0, 0.0, 0.0},
                                        simulation.stream());
      simulation.synchronize();
    });
    visualizer.visualize_written(static_cast<int64_t>(step), ms_since(start));
  };
  frame(0);
  for (uint64_t step = 0; step < plan.steps;) {
    const uint64_t next = std::min(plan.steps, (step / plan.every + 1) * plan.every);
    const Clock::time_point start = Clock::now();
    step_or_stop_all(ranks, [&] {
      injected_failure(plan, ranks.rank(), step + 1, next);
      simulation.advance(next - step);
      simulation.synchronize();  // the DEM's time, not the next frame's
    });
    report.simulation_ms += ms_since(start);
    step = next;
    if (step % plan.every == 0) frame(step);
    progress.update(step, step / plan.every + 1);
  }
  report.exchange_ms = simulation.exchange_ms();
}

}  // namespace vki::apps
