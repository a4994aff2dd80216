// The flags of `vkinsitu demo` and the run they describe: the fluidized bed (dem::DemConfig scaled
// to the particle count), how many steps, which steps are visualized, and the vki_config the
// in situ API renders with. Defaults depend on the Vulkan device the run resolves to: a discrete
// GPU gets a bigger bed and image than lavapipe (docs/demo.md says how they were chosen).
#pragma once

#include <cstdint>
#include <string>

#include "dem/config.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::apps {

// As typed; empty means "the default for this device".
struct DemoFlags {
  std::string particles, steps, every, size, threads;
  std::string out = "out", device = "auto", backend;  // backend empty: auto
  std::string camera, view, shading = "phong", scalar_range, strategy = "auto", codec = "exact";
  std::string pipeline = "auto", write = "background";
  bool async = false, json = false, no_video = false;
};

struct DemoPlan {
  dem::DemConfig dem;
  uint64_t steps = 0, every = 0;
  unsigned threads = 1;  // DEM threads per rank
  vki_config vis{};      // output = <out>/frame_{step:06}.png
  std::string out_dir, device_name;
  bool gpu_defaults = false, async = false, json = false, video = true;
  bool cuda = false;  // --backend cuda: the DEM steps on the GPU and writes the frames' buffers
  // Test hook, VKINSITU_DEMO_FAIL=RANK:STEP: that rank's DEM throws at that step, so the test
  // can see a failure on one rank stop them all (step_or_stop_all). -1: none.
  int fail_rank = -1;
  uint64_t fail_step = 0;
};

// Throws the hook's failure when this rank's DEM is about to run steps [first, last].
void injected_failure(const DemoPlan& plan, int rank, uint64_t first, uint64_t last);

// Where the run happens, as found before the plan is made.
struct DemoMachine {
  bool gpu = false;             // every rank resolved --device to a discrete GPU
  std::string device_name;      // the Vulkan device's
  unsigned ranks_per_node = 1;  // splits the cores between a node's ranks when --threads is absent
  int ranks = 1;
  bool cuda = false;  // a CUDA build with a CUDA device: --backend cuda and --pipeline ggg work
};

// The backend --backend names, or the default: cuda on a CUDA machine without --async (the CUDA
// DEM has no snapshot to render from), otherwise cpu.
bool wants_cuda(const DemoFlags& flags, bool cuda_machine);

// Throws UsageError naming the flag for every bad value, before anything is written or run.
DemoPlan make_demo_plan(const DemoFlags& flags, const DemoMachine& machine);

// What every rank must agree on (DemoRanks::agree): the bed, the steps, the frames' size and files.
std::string describe_run(const DemoPlan& plan);

// The bed for `particles`: the default 20 000-particle scene scaled by (particles / 20 000)^(1/3)
// in every direction, with jets in proportion, so a bigger run is the same bed, wider and deeper.
dem::DemConfig fluidized_bed(uint64_t particles);

}  // namespace vki::apps
