#version 460
// Compute rasterizer, the last step of pass 1 with occlusion culling on GPUs: tests the survivor
// list rasterize_occluded_list.comp appended (common/survivor_list.glsl) against the hiz marks
// again, now that every sphere of the chunk has marked, and draws what is left, in
// screen-binned order where the binning passes sorted the list (`order` set in this pass's
// RasterParams). A fixed grid strides over the list, so every lane has a footprint while any
// are left, and the lanes at work at any time draw neighbouring slots: in binned order, a few
// bins' keys.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

void main() {
  RasterParams p = pc.params;
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  uint lanes = gl_NumWorkGroups.x * gl_NumWorkGroups.y * 128u;
  uint listed = Survivors(p.survivors).count;
  uint hidden = 0u;
  for (uint slot = thread; slot < listed; slot += lanes) {
    Footprint f = p.order != 0ul ? survivor_footprint(Order(p.order).v[slot]) : load_survivor(slot);
    if (occluded(f.c, f.radius, f.box)) {
      ++hidden;
    } else {
      draw_footprint(f);
    }
  }
  hidden = subgroupAdd(hidden);
  if (subgroupElect() && hidden > 0u)
    atomicAdd(counter_slot(gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID).occluded, hidden);
}
