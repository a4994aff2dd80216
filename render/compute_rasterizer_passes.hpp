// What the compute rasterizer's frames (compute_rasterizer.cpp) and the recording of their passes
// (compute_rasterizer_record.cpp) share: pass 1's workgroup size and the culling pass's push
// constants, the hiz's size, the timestamps' slots, and the barrier after the keys are written.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>

#include "render/frame.hpp"
#include "shaders/common/raster_params.glsl"
#include "vk/buffer.hpp"

namespace vki::raster_frame {

// Pass 1's workgroups (rasterize_small.comp and its culled forms, occluders.comp,
// occluder_history.comp).
constexpr uint32_t kSmallGroup = 128;
// The workgroups of kSmallGroup that take `items`, one an invocation.
inline uint64_t small_groups(uint64_t items) { return (items + kSmallGroup - 1) / kSmallGroup; }

// rasterize_occluded_list.comp's push constants: the frame parameters and the part of its grid
// (raster.glsl's VKI_PUSH_GROUP_BASE).
struct CullPush {
  uint64_t params;
  uint32_t group_base, group_count;
};

// Occlusion culling's hiz blocks (common/hiz.glsl) across and down an image.
inline uint32_t hiz_blocks_x(const FrameRequest& request) {
  return (request.width + glsl::kHizBlockSide - 1) / glsl::kHizBlockSide;
}
inline uint64_t hiz_blocks_down(const FrameRequest& request) {
  return (request.height + glsl::kHizBlockSide - 1) / glsl::kHizBlockSide;
}
// Its tiles, a word each (those of its blocks past the image too), and their bytes.
inline uint64_t hiz_tiles(const FrameRequest& request) {
  return uint64_t{hiz_blocks_x(request)} * hiz_blocks_down(request) * 4;
}
inline uint64_t hiz_bytes(const FrameRequest& request) {
  return hiz_tiles(request) * sizeof(uint32_t);
}
// The occluder history's bytes: a particle a pixel, a tile's four in one uvec4
// (common/raster.glsl's HistoryTile).
static_assert(glsl::kHizTileSide == 2, "HistoryTile holds the 2 x 2 pixels of a hiz tile");
inline uint64_t history_bytes(const FrameRequest& request) {
  return hiz_tiles(request) * 4 * sizeof(uint32_t);
}

// hiz_dilate.comp's workgroups, one a coarse word: kCoarseTiles x kCoarseTiles tiles each, two
// tiles a block each way.
// Its 128 invocations take whole rows of the square, the same number each (kRowsEach there).
static_assert(128 % glsl::kCoarseTiles == 0 && glsl::kCoarseTiles * glsl::kCoarseTiles % 128 == 0);
inline uint64_t dilate_groups(const FrameRequest& request) {
  const uint64_t across = uint64_t{hiz_blocks_x(request)} * 2, down = hiz_blocks_down(request) * 2;
  const uint64_t side = glsl::kCoarseTiles;
  return (across + side - 1) / side * ((down + side - 1) / side);
}

// The key image written by shaders of `stages`, made visible to what reads it next: the shade and
// decode passes, copies, or the host.
inline void keys_written_barrier(VkCommandBuffer cb, VkPipelineStageFlags stages) {
  vk::barrier(cb, stages, VK_ACCESS_SHADER_WRITE_BIT,
              VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                  VK_PIPELINE_STAGE_HOST_BIT,
              VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                  VK_ACCESS_HOST_READ_BIT);
}

// Every bin's segments of at most kSegmentParticles: no more than one per bin plus one per
// kSegmentParticles particles.
inline uint64_t segment_capacity(uint64_t particles) {
  return (particles + glsl::kSegmentParticles - 1) / glsl::kSegmentParticles + glsl::kScreenBins;
}

// The timestamps of chunk c: kChunkStamps slots from 1 + kChunkStamps * c (slot 0 starts the
// frame). Only those of the passes a frame runs are written, and only those are read.
enum ChunkStamp : uint32_t {
  kBinsStart,
  kBinsEnd,
  kMarksStart,  // occlusion culling: the hiz marks of every particle or a sample
  kCullStart,   // then pass 1, culled behind them (and marking where it lists its survivors)
  kCullEnd,     // then the survivor list's pass: its binning, if binned, testing and drawing
  kSurvivorBinsEnd,
  kSurvivorsEnd,
  kChunkStamps
};

inline uint32_t chunk_stamp(size_t chunk, ChunkStamp stamp) {
  return static_cast<uint32_t>(1 + kChunkStamps * chunk + stamp);
}

}  // namespace vki::raster_frame
