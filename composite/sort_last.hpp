// One sort-last frame: every rank renders its own particles into keys, the ranks composite the
// keys (executor.hpp), and the root decodes the result. The colour image and, when asked for,
// the ID image are composited separately (an ID payload is a global particle index, which the
// compact codec cannot carry: IDs travel sparse when compact is chosen).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "composite/executor.hpp"
#include "composite/transport.hpp"
#include "composite/vulkan_key_image.hpp"
#include "render/compute_rasterizer.hpp"

namespace vki::composite {

enum class CombineBackend { Cpu, Vulkan };
CombineBackend parse_combine_backend(const std::string& text);
const char* combine_backend_name(CombineBackend backend);

// The extension point for combine backends and transports that live outside composite/ (the
// CUDA ones: cuda_interop/cuda_compositor.hpp), so composite/ never includes CUDA headers. When
// `run` is set it composites the keys in the rendered key buffer in place, leaving the result
// there, instead of `backend`; `name` goes into the settings every rank must agree on.
struct KeyCompositor {
  std::string name;
  std::function<CompositeStats(Transport& transport, vk::Buffer& keys, uint32_t width,
                               uint32_t height, const CompositeOptions& options,
                               CompositeBuffers& buffers, bool empty)>
      run;
};

// The host and staging memory of one rank's sort-last frames, kept by a caller that renders
// frame after frame (and destroyed before the Vulkan context): a frame after the first then
// allocates none of it. It holds the messages of the largest round and, for the Vulkan combine,
// a device copy of the largest received region and (on a discrete GPU) its decoded keys and
// staging: with 2 ranks at 4096², ~190 MiB on lavapipe, ~320 MiB of host memory on a GPU.
struct SortLastWorkspace {
  CompositeBuffers messages;
  VulkanKeyScratch vulkan;          // its staging also serves the CPU combine's copies
  std::vector<uint64_t> host_keys;  // the CPU combine's copy of the image
};

struct SortLastOptions {
  CompositeOptions composite;
  CombineBackend backend = CombineBackend::Vulkan;
  KeyCompositor compositor;  // overrides `backend` when its `run` is set
  // Later: the decoded RGBA stays on the device for the caller (ComputeRasterizer::read_rgba),
  // and the frame's rgba is empty. A rank's own choice, not agreed.
  Readback rgba_readback = Readback::Now;
  // False: this rank decodes none of the composited image (no resolve, no readback; the frame
  // holds no pixels), for a rank whose image nobody reads. A rank's own choice, not agreed.
  bool decode = true;
};

struct RankReport {  // what one rank did, for the root's statistics
  FrameCounts counts;
  double render_ms = 0, composite_ms = 0;
  uint64_t bytes_sent = 0, bytes_received = 0;
};

struct SortLastFrame {
  Frame frame;  // root (gather): the whole image; otherwise its final region's rows are valid
  Region final_region;
  CompositeStats color, ids;
  std::vector<RankReport> ranks;  // every rank's report, in rank order (filled on every rank)
  FrameCounts totals;             // counts summed over ranks
};

// Everything about a frame that every rank must agree on (size, camera to the bit, style,
// strategy, codec, outputs), as one comparable line.
std::string frame_settings(const FrameRequest& request, const SortLastOptions& options);

// Collective. `share` is this rank's particles (global_index set); every rank passes the same
// request and options (checked: a disagreement is an error on every rank, before any exchange).
// The composite works in `workspace`. `rgba_storage` becomes the frame's RGBA vector, its
// capacity reused: a caller rendering frame after frame passes an earlier frame's, so a large
// image's host memory is not faulted in again each frame (glibc maps allocations above 32 MiB
// afresh every time).
SortLastFrame render_sort_last(Transport& transport, vk::Context& context,
                               ComputeRasterizer& rasterizer, const Particles& share,
                               const FrameRequest& request, const SortLastOptions& options,
                               SortLastWorkspace& workspace,
                               std::vector<uint32_t> rgba_storage = {});
// The same, rendering `share` in place (zero copy: ComputeRasterizer::use_shared). Its IDs are
// local indices; the caller orders the buffers' writes before the call and acquires them.
SortLastFrame render_sort_last(Transport& transport, vk::Context& context,
                               ComputeRasterizer& rasterizer, const SharedSpheres& share,
                               const FrameRequest& request, const SortLastOptions& options,
                               SortLastWorkspace& workspace,
                               std::vector<uint32_t> rgba_storage = {});

}  // namespace vki::composite
