// Hands the DEM's particles to the in situ API at the visualized steps, synchronously or, with
// --async, on a render thread from a snapshot (a copy of the arrays) while the main thread steps
// on. Synchronous frames attach the simulation's own position and radius arrays (no copy; only
// the speed, the colour scalar, is computed). Either way the main thread's cost is measured the
// same way: hidden time = (sum of visualize times) - (time the main thread waited for them).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "apps/demo_ranks.hpp"
#include "dem/simulation.hpp"
#include "util/background_job.hpp"
#include "vkinsitu/vkinsitu.hpp"

namespace vki::apps {

// This rank's totals over every frame, in milliseconds.
struct VisTotals {
  uint64_t frames = 0;
  double snapshot_ms = 0;  // main thread: speeds (and, async, the copy of the arrays)
  double prepare_ms = 0, render_ms = 0, composite_ms = 0, write_ms = 0;  // vki_frame_stats
  double visualize_ms = 0;  // vki_visualize calls, whole
  double waited_ms = 0;     // main thread blocked on them (all of visualize_ms when synchronous)
  // The main thread's visualization time up to the second frame: the first frame, which also
  // sets up (pipelines, buffers, imports) and so is reported apart from the steady state.
  double first_frame_ms = 0;
  vki_frame_stats first_stats{};  // the first rendered frame's stages, where its time went
  // The float32 rounding of positions (vki_frame_stats) in the frame where it was coarsest
  // against the spheres: the particles move, so a later frame may round more. 0: float64.
  double float32_position_step = 0, float32_step_per_radius = 0;
  double bytes_sent = 0, bytes_received = 0, validation_messages = 0;
};

class DemoVisualizer {
 public:
  // `ranks`: a snapshot that fails on one rank only (out of host memory) stops them all.
  DemoVisualizer(vkinsitu::Context& context, DemoRanks& ranks, bool async);
  DemoVisualizer(const DemoVisualizer&) = delete;
  DemoVisualizer& operator=(const DemoVisualizer&) = delete;

  // Collective. Synchronous: renders now. Async: waits for the previous frame, snapshots, returns.
  // Rethrows a failed frame's vkinsitu::Error.
  void visualize(const dem::Simulation& simulation, int64_t step);
  // Waits for the frame in flight; rethrows its error.
  void finish();
  // Zero copy (--backend cuda, synchronous only): the simulation has just written the buffers
  // vki_allocate_particles gave, which took `write_ms` (counted as the snapshot); renders now.
  void visualize_written(int64_t step, double write_ms);

  const VisTotals& totals() const { return totals_; }
  // The PNGs written, in order (rank 0; empty elsewhere).
  const std::vector<std::string>& frames() const { return frames_; }

 private:
  struct Snapshot {
    std::vector<double> x, y, z, radius, speed;
  };
  void capture(const dem::Simulation& simulation, bool copy);
  void render(int64_t step);  // attach the snapshot's arrays, visualize, account
  void account(const vki_frame_stats& stats);
  void wait_idle();    // main thread, async
  void begin_frame();  // main thread, before a frame's snapshot: notes where the first one ended

  vkinsitu::Context& context_;
  DemoRanks& ranks_;
  Snapshot snapshot_;
  vki_particle_arrays arrays_{};
  VisTotals totals_;
  std::vector<std::string> frames_;
  uint64_t begun_ = 0;  // frames begun on the main thread

  std::optional<BackgroundJob> worker_;  // the render thread, async only
};

}  // namespace vki::apps
