// `vkinsitu demo --backend cuda` (CUDA builds only): the fluidized bed stepped by
// dem::CudaSimulation on the GPU, visualized with zero copy. The in situ API allocates the
// particle buffers in CUDA memory (vki_allocate_particles, VKI_MEMORY_CUDA); at every visualized
// step the DEM writes positions, radii and speeds straight into them, device to device, and
// vki_visualize renders them in place. Nothing crosses to the host but the image, and, under
// mpirun, each step's slab edges (dem/cuda/slab_exchange.hpp).
#pragma once

#include <string>

#include "apps/demo_options.hpp"
#include "apps/demo_progress.hpp"
#include "apps/demo_ranks.hpp"
#include "apps/demo_report.hpp"
#include "apps/demo_visualizer.hpp"
#include "vkinsitu/vkinsitu.hpp"

namespace vki::apps {

// Whether this process sees a CUDA device.
bool cuda_machine();
// The --device request the Vulkan side must use: `requested`, or for "auto" the Vulkan device
// that is CUDA device `cuda_device` (by UUID), which the zero-copy buffers require.
std::string cuda_vulkan_device(const std::string& requested, int cuda_device);

// Runs plan.steps steps, visualizing step 0 and every plan.every-th; adds the DEM's GPU time
// (steps enqueued until the stream drained) to report.simulation_ms, its slab exchange's to
// report.exchange_ms.
void run_cuda_bed(const DemoPlan& plan, DemoRanks& ranks, vkinsitu::Context& context,
                  DemoVisualizer& visualizer, DemoProgress& progress, DemoReport& report);

}  // namespace vki::apps
