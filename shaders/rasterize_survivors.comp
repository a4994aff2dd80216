#version 460
// Compute rasterizer, the last step of pass 1 with occlusion culling on GPUs: draws the survivor
// list rasterize_occluded_list.comp appended (common/draw_particle.glsl). A fixed grid strides
// over the list, so every lane has a footprint while any are left.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  uint lanes = gl_NumWorkGroups.x * gl_NumWorkGroups.y * 128u;
  uint listed = min(Survivors(pc.params.survivors).count, pc.params.survivor_capacity);
  for (uint slot = thread; slot < listed; slot += lanes) draw_footprint(load_survivor(slot));
}
