#version 460
// Compute rasterizer, pass 1 with occlusion culling on GPUs, after the first hiz marks
// (raster_params.glsl): one thread per particle, in input or screen-binned order. The spheres it
// keeps mark the hiz, and their small footprints are appended to the survivor list (one atomic a
// workgroup), which rasterize_survivors.comp tests again and draws with every lane busy; large
// ones go to pass 2 from here. It draws only splats: no footprint's pixel loop is in this
// pipeline, whose registers would limit the workgroups that hide its reads' latency. Its counts
// reach the counters once a workgroup (VKI_GROUP_COUNTERS, common/draw_particle.glsl).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#define VKI_GROUP_COUNTERS
#define VKI_MARKS_KEPT
#define VKI_HIZ_TEST_UNROLLED
#include "common/draw_particle.glsl"

// The places of the input pass 1 reads from at once (RasterOptions::cull_streams): a constant, so
// that the divisions below are multiplies (id 6; 5 is the occluders' kMarkedRunsEvery).
layout(constant_id = 6) const uint kCullStreams = 1u;

shared uint group_listed, group_first;

void main() {
  RasterParams p = pc.params;
  // Workgroups start in order of their ids: consecutive ids take their particles from
  // kCullStreams places spread over the input, each walked in order, so that in input sorted in
  // space (cell order) the spheres drawn at one time are spread over the scene too, and
  // each finds the marks of those before it in front (raster_params.glsl).
  // A grid split over two dimensions (vk::grid_for) may hold more workgroups than the streams:
  // those past them have no particles.
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  uint stream_groups = ((p.count + 127u) / 128u + kCullStreams - 1u) / kCullStreams;
  uint along = group / kCullStreams;
  uint thread = ((group % kCullStreams) * stream_groups + along) * 128u + gl_LocalInvocationID.x;
  if (gl_LocalInvocationID.x == 0u) group_listed = 0u;
  begin_group_counts();
  Footprint f;
  bool draw = classify_particle(thread, along < stream_groups && thread < p.count, f);
  bool listed = draw && !f.large;
  // The workgroup's footprints take one run of slots: each subgroup its part of it (a shared
  // atomic), the workgroup the run (one atomic on the list's count).
  uvec4 ballot = subgroupBallot(listed);
  uint appended = subgroupBallotBitCount(ballot), first = 0u;
  if (subgroupElect() && appended > 0u) first = atomicAdd(group_listed, appended);
  barrier();
  if (gl_LocalInvocationID.x == 0u && group_listed > 0u)
    group_first = atomicAdd(Survivors(p.survivors).count, group_listed);
  barrier();
  uint slot = group_first + subgroupBroadcastFirst(first) + subgroupBallotExclusiveBitCount(ballot);
  if (listed) {
    store_survivor(slot, f);
  } else if (draw) {
    hand_to_large_pass(f);
  }
  flush_group_counts();
}
