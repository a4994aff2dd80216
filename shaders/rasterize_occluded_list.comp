#version 460
// Compute rasterizer, pass 1 with occlusion culling on GPUs, after the hiz marks
// (raster_params.glsl): one thread per particle, in input or screen-binned order. The small
// footprints left to draw are appended to the survivor list (one atomic a workgroup), which
// rasterize_survivors.comp draws next with every lane busy; large ones go to pass 2 from here, as
// do footprints past the list's capacity to drawing in place. Its counts reach the counters once a
// workgroup (VKI_GROUP_COUNTERS, common/draw_particle.glsl).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#define VKI_GROUP_COUNTERS
#include "common/draw_particle.glsl"

shared uint group_listed, group_first;

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  if (gl_LocalInvocationID.x == 0u) group_listed = 0u;
  begin_group_counts();
  Footprint f;
  bool draw = classify_particle(thread, thread < pc.params.count, f);
  bool listed = draw && listable(f);
  // The workgroup's footprints take one run of slots: each subgroup its part of it (a shared
  // atomic), the workgroup the run (one atomic on the list's count).
  uvec4 ballot = subgroupBallot(listed);
  uint appended = subgroupBallotBitCount(ballot), first = 0u;
  if (subgroupElect() && appended > 0u) first = atomicAdd(group_listed, appended);
  barrier();
  if (gl_LocalInvocationID.x == 0u && group_listed > 0u)
    group_first = atomicAdd(Survivors(pc.params.survivors).count, group_listed);
  barrier();
  uint slot = group_first + subgroupBroadcastFirst(first) + subgroupBallotExclusiveBitCount(ballot);
  if (listed && slot < pc.params.survivor_capacity) {
    store_survivor(slot, f);
  } else if (draw) {
    draw_footprint(f);
  }
  flush_group_counts();
}
