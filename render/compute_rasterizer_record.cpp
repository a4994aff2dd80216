// ComputeRasterizer: the recording of a frame's passes into one command buffer, chunk after chunk:
// the screen-bin sort, pass 1 (with occlusion culling, its marks, the culling pass and the
// survivor list's pass) and the large pass.
#include <algorithm>

#include "render/compute_rasterizer.hpp"
#include "render/compute_rasterizer_passes.hpp"

namespace vki {

using namespace raster_frame;

namespace {

// Workgroups striding over the survivor list: enough to fill an H100 (132 SMs, 16 each).
constexpr uint64_t kSurvivorGroups = 4096;

}  // namespace

// The counting sort of shaders/common/screen_bins.glsl (tally, scan, scatter) in `groups`
// workgroups: bin_groups of the particles, most_bin_groups of the survivor list's capacity.
void ComputeRasterizer::record_screen_bins(VkCommandBuffer cb, uint64_t params, uint64_t groups,
                                           const vk::ComputePipeline& count,
                                           const vk::ComputePipeline& scatter) {
  const vk::Grid grid = vk::grid_for(groups, context_.info().max_compute_work_group_count[0]);
  count.dispatch(cb, &params, grid.x, grid.y);
  vk::compute_to_compute_barrier(cb);
  bin_scan_pass_.dispatch(cb, &params, 1);
  vk::compute_to_compute_barrier(cb);
  scatter.dispatch(cb, &params, grid.x, grid.y);
  vk::compute_to_compute_barrier(cb);
}

// One command buffer for all chunks: each reads its own RasterParams slot and starts with
// empty large-pass lists and bins; the keys and counters accumulate over the chunks.
void ComputeRasterizer::record_raster(VkCommandBuffer cb, const FrameRequest& request,
                                      const PassChoice& passes, vk::Timestamps& timestamps) {
  const auto [binned, tiles, occlusion, survivors_binned, pixels_batched] = passes;
  VkPipelineStageFlags raster_stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  if (graphics_pass_) raster_stages = GraphicsSpherePass::kShaderStages;
  // Only this image's keys: the buffer keeps the size of the largest image rendered so far.
  const VkDeviceSize key_bytes = uint64_t{request.width} * request.height * sizeof(uint64_t);
  vkCmdFillBuffer(cb, keys_.handle(), 0, key_bytes, 0xffffffffu);
  vkCmdFillBuffer(cb, counters_.handle(), 0, VK_WHOLE_SIZE, 0);
  // The hiz marks hold over the whole frame, since keys only decrease: each chunk's cull behind
  // those of the chunks before and its own.
  if (occlusion) vkCmdFillBuffer(cb, hiz_.handle(), 0, hiz_bytes(request), 0xffffffffu);
  for (size_t c = 0; c < chunks_.size(); ++c) {
    if (c > 0)
      vk::barrier(cb, raster_stages, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cb, large_list_.handle(), 0, sizeof(uint32_t), 0);
    vkCmdFillBuffer(cb, large_tiles_.handle(), 0, sizeof(uint32_t), 0);
    if (binned) vkCmdFillBuffer(cb, bins_.handle(), 0, VK_WHOLE_SIZE, 0);
    if (occlusion && survivors_pass_) vkCmdFillBuffer(cb, survivors_.handle(), 0, 4, 0);
    if (survivors_binned) vkCmdFillBuffer(cb, survivor_bins_.handle(), 0, VK_WHOLE_SIZE, 0);
    vk::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, raster_stages,
                VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    const uint64_t count = chunks_[c].count;
    uint64_t params = params_.address() + c * sizeof(glsl::RasterParams);
    if (graphics_pass_) {
      graphics_pass_->record(cb, params, request.width, request.height, count);
      continue;
    }
    if (binned) {
      timestamps.write(cb, chunk_stamp(c, kBinsStart));
      record_screen_bins(cb, params, bin_groups(count), bin_count_pass_, bin_scatter_pass_);
      timestamps.write(cb, chunk_stamp(c, kBinsEnd));
    }
    if (tiles) {
      vk::Grid grid =
          vk::grid_for(segment_capacity(count), context_.info().max_compute_work_group_count[0]);
      pass1(*tile_pass_, passes).dispatch(cb, &params, grid.x, grid.y);
    } else {
      record_small_pass(cb, request, params, c, passes, timestamps);
    }
    vk::compute_to_compute_barrier(cb);
    large_pass_.dispatch(cb, &params, count ? options_.large_groups : 0);
  }
  keys_written_barrier(cb, raster_stages);
}

// Pass 1 one thread per particle; with occlusion culling, culled behind the hiz marks and marking
// them (rasterize_occluded_list.comp, cull_batches_ particles a thread, then its survivors,
// binned or not, from a second slot; or rasterize_occluded.comp).
void ComputeRasterizer::record_small_pass(VkCommandBuffer cb, const FrameRequest& request,
                                          uint64_t params, size_t chunk, const PassChoice& passes,
                                          vk::Timestamps& timestamps) {
  const uint32_t max_groups = context_.info().max_compute_work_group_count[0];
  const uint64_t count = chunks_[chunk].count;
  const bool occlusion = passes.culled;
  const uint64_t groups = small_groups(count);
  if (occlusion) {
    timestamps.write(cb, chunk_stamp(chunk, kMarksStart));
    const bool history = marks_history(request);
    if (chunk == 0 && history) {  // once a frame: the marks hold over every chunk
      const uint64_t tile_groups = small_groups(hiz_tiles(request));
      const vk::Grid tiles = vk::grid_for(tile_groups, max_groups);
      history_pass_->dispatch(cb, &params, tiles.x, tiles.y);
      vk::compute_to_compute_barrier(cb);
    }
    const uint64_t runs_every = history ? history_sample_.runs_every : marked_runs_every_;
    const uint64_t run = uint64_t{glsl::kMarkedRun} * runs_every;
    const uint64_t marking = (count + run - 1) / run * glsl::kMarkedRun;
    const vk::Grid marks = vk::grid_for(small_groups(marking), max_groups);
    (history ? history_sample_.pass : occluders_pass_)->dispatch(cb, &params, marks.x, marks.y);
    vk::compute_to_compute_barrier(cb);
    const auto dilate = [&] {  // the marks so far, for the culling pass's one-word test
      if (!dilate_pass_) return;
      const vk::Grid dilated = vk::grid_for(dilate_groups(request), max_groups);
      dilate_pass_->dispatch(cb, &params, dilated.x, dilated.y);
      vk::compute_to_compute_barrier(cb);
    };
    dilate();
    timestamps.write(cb, chunk_stamp(chunk, kCullStart));
    // As many workgroups as the list pass's streams hold, of cull_batches_ particles a thread
    // (rasterize_occluded_list.comp; one stream and one batch where it has none), in
    // cull_parts_ parts of consecutive workgroups: each part the next stretch of every stream.
    const uint64_t runs = (groups + cull_batches_ - 1) / cull_batches_;
    const uint64_t streamed = (runs + cull_streams_ - 1) / cull_streams_ * cull_streams_;
    const vk::ComputePipeline& cull = pass1(*occluded_pass_, passes);
    for (uint64_t part = 0, done = 0; part < cull_parts_; ++part) {
      const uint64_t end = streamed * (part + 1) / cull_parts_;
      if (part > 0) {
        vk::compute_to_compute_barrier(cb);
        dilate();
      }
      const CullPush push{params, static_cast<uint32_t>(done), static_cast<uint32_t>(end - done)};
      const vk::Grid grid = vk::grid_for(end - done, max_groups);
      cull.dispatch(cb, &push, grid.x, grid.y);
      done = end;
    }
    timestamps.write(cb, chunk_stamp(chunk, kCullEnd));
  } else {
    const vk::Grid grid = vk::grid_for(groups, max_groups);
    pass1(small_pass_, passes).dispatch(cb, &params, grid.x, grid.y);
  }
  if (occlusion && survivors_pass_) {
    vk::compute_to_compute_barrier(cb);
    const uint64_t survivor_params = params + chunks_.size() * sizeof(glsl::RasterParams);
    const uint64_t capacity = largest_chunk_;
    if (passes.survivors_binned) {
      record_screen_bins(cb, survivor_params, most_bin_groups(capacity), *survivor_count_pass_,
                         *survivor_scatter_pass_);
      timestamps.write(cb, chunk_stamp(chunk, kSurvivorBinsEnd));
    }
    const uint64_t groups = small_groups(capacity);
    pass1(*survivors_pass_, passes)
        .dispatch(cb, &survivor_params,
                  static_cast<uint32_t>(std::min({groups, kSurvivorGroups, uint64_t{max_groups}})));
    timestamps.write(cb, chunk_stamp(chunk, kSurvivorsEnd));
  }
}

}  // namespace vki
