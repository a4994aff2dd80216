// What every rank must know about the whole scene before a frame, gathered in one collective:
// the bounds of all particles (for the auto view), whether every rank holding particles has a
// scalar (for colour "auto"), the scalar range over all ranks, where this rank's particles
// start in the global numbering (ID colours must not depend on the split), and the coarsest
// float32 rounding of any rank's positions. Both `vkinsitu render` under mpirun and the in situ
// API agree on it this way, so they colour, frame and number a scene the same.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "composite/transport.hpp"
#include "io/float32_precision.hpp"
#include "io/particles.hpp"
#include "render/camera.hpp"
#include "render/style.hpp"

namespace vki::composite {

struct SceneSummary {
  Bounds bounds;                     // empty when no rank holds a valid particle
  bool all_have_scalar = false;      // ranks without particles abstain; false if all abstain
  std::pair<double, double> scalar;  // finite min..max over all ranks; lo > hi when none
  uint64_t first_index = 0;          // particles on the ranks before this one
  uint64_t total = 0;
  std::optional<Float32Precision> float32;  // the coarsest rank's; nullopt when none has float32
  int float32_rank = 0;                     // the rank it came from
};

// What one rank contributes: computed from host particles here, or on the GPU for particles in
// CUDA memory (insitu/cuda_particles.hpp), and agreed on the same way.
struct LocalSummary {
  uint64_t count = 0;
  bool has_scalar = false;
  Bounds bounds;                                          // of the valid spheres
  std::pair<double, double> scalar{INFINITY, -INFINITY};  // finite min..max; lo > hi when none
  std::optional<Float32Precision> float32;                // float32 positions: their rounding
};
LocalSummary summarize_local(const Particles& mine);

// Collective: every rank passes its own summary.
SceneSummary agree_scene(Transport& transport, const LocalSummary& mine);
inline SceneSummary summarize_scene(Transport& transport, const Particles& mine) {
  return agree_scene(transport, summarize_local(mine));
}

// The style's colours for the whole scene, the same on every rank: colour "auto" (color_auto)
// becomes scalar when every rank holding particles has a scalar, else uniform; a scalar colour
// map without a named range spans every rank's scalars, or 0..1 if no rank has a finite one.
void resolve_colors(RenderStyle& style, bool color_auto, const SceneSummary& scene);

// Particles are numbered rank after rank in 32-bit IDs: a UsageError when the ranks hold more.
void require_32bit_numbering(const SceneSummary& scene);

}  // namespace vki::composite
