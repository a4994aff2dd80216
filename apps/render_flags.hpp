// The flags of `vkinsitu render` and what single-rank and sort-last runs share: vetting the
// outputs before any work, turning flags into a FrameRequest, writing the outputs together, and
// reporting (text summary or JSON).
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

#include "io/float32_precision.hpp"
#include "io/particles.hpp"
#include "render/compute_rasterizer.hpp"
#include "render/frame.hpp"
#include "util/clock.hpp"
#include "vk/device_info.hpp"

namespace vki::apps {

struct RenderFlags {
  std::string particles, out, size = "1024x1024", camera, view, shading = "phong";
  std::string color_by = "auto", scalar_column, scalar_range, background = "26,26,26";
  std::string color = "230,150,60", depth_out, id_out, device = "auto", quality = "exact";
  std::string renderer = "compute", screen_bins = "auto", shared_tiles = "auto";
  std::string deferred_shading = "auto", occlusion_culling = "auto";
  double splat_below = FrameRequest{}.splat_below_px;
  // Sort-last, under an MPI launcher:
  std::string strategy = "auto", radix, codec = "exact", partition = "slab-x", gather = "root";
  std::string combine = "vulkan";
  std::string pipeline, transport;     // empty: host-mpi with --combine
  std::string placement = "identity";  // identity | auto | R0,R1,... (topology.hpp)
  bool json = false;
};

// What --pipeline and --transport resolve to: GGG = CUDA combine over a GPU transport (cuda-ipc
// unless --transport says otherwise), GCG = CUDA combine over host-mpi, GCC = CPU combine over
// host-mpi; without --pipeline, host-mpi with --combine. Throws UsageError for bad values, and
// for the CUDA combine where CUDA is not built or no CUDA device is present.
struct PipelineChoice {
  std::string transport;  // host-mpi | cuda-ipc | nccl | cuda-aware-mpi
  std::string combine;    // vulkan | cpu | cuda
};
PipelineChoice choose_pipeline(const RenderFlags& f);

// load_particles, with running out of host memory reported as bad input naming the spec.
Particles load_input(const std::string& spec, const std::string& scalar_column);

// --renderer and --screen-bins as the rasterizer's options; throws UsageError for bad values.
RasterOptions raster_options(const RenderFlags& f);

// Throws UsageError unless every output path has the right extension, an existing directory,
// and names a file distinct from the other outputs.
void check_outputs(const RenderFlags& f);

// `bounds` and `particles` are what the camera fit and `--color-by auto` look at: the whole
// scene, also when this rank holds only a share of it.
FrameRequest make_request(const RenderFlags& f, const Particles& particles, const Bounds& bounds);

// Writes the requested outputs of `frame` (rows `row_begin` onwards, `frame.height` of them when
// tile_rows is 0) to `out`, `depth_out`, `id_out`; all appear together or none does.
double write_outputs(const std::string& out, const std::string& depth_out,
                     const std::string& id_out, const Frame& frame, uint32_t row_begin = 0,
                     uint32_t rows = 0);

// Float32 input's position rounding (io/float32_precision.hpp): a warning on stderr where it
// degrades the image, and the --json entry saying by how much (null for float64 input).
void warn_if_degraded(const std::optional<Float32Precision>& p, const std::string& spec);
nlohmann::json float32_json(const std::optional<Float32Precision>& p);

nlohmann::json frame_json(const std::string& out, const Frame& frame, const vk::DeviceInfo& device,
                          double load_ms, double encode_ms, double total_ms);
void print_summary(const RenderFlags& f, const Frame& frame, const vk::DeviceInfo& device,
                   double load_ms, double encode_ms, double total_ms);

}  // namespace vki::apps
