#version 460
// Compute rasterizer, pass 1 after the occlusion sample, on GPUs (raster_params.glsl): one thread
// per particle of the rest, in input or screen-binned order. The small footprints left to draw
// are appended to the survivor list (one atomic a subgroup), which rasterize_survivors.comp draws
// next with every lane busy; large ones go to pass 2 from here, as do footprints past the
// list's capacity to drawing in place. Its counts reach the counters once a workgroup
// (VKI_GROUP_COUNTERS, common/draw_particle.glsl).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#define VKI_GROUP_COUNTERS
#include "common/draw_particle.glsl"

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  begin_group_counts();
  Footprint f;
  bool sampled = thread % kOcclusionSampleStride == 0u;
  bool draw = classify_particle(thread, thread < pc.params.count && !sampled, f);
  bool listed = draw && listable(f);
  uvec4 ballot = subgroupBallot(listed);
  uint appended = subgroupBallotBitCount(ballot), first = 0u;
  if (subgroupElect() && appended > 0u)
    first = atomicAdd(Survivors(pc.params.survivors).count, appended);
  uint slot = subgroupBroadcastFirst(first) + subgroupBallotExclusiveBitCount(ballot);
  if (listed && slot < pc.params.survivor_capacity) {
    store_survivor(slot, f);
  } else if (draw) {
    draw_footprint(f);
  }
  flush_group_counts();
}
