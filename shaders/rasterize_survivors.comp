#version 460
// Compute rasterizer, the last step of pass 1 with occlusion culling on GPUs: draws the survivor
// list rasterize_occluded_list.comp appended (common/survivor_list.glsl), in screen-binned order
// where the binning passes sorted it (`order` set in this pass's RasterParams). A fixed grid
// strides over the list, so every lane has a footprint while any are left, and the lanes at
// work at any time draw neighbouring slots: in binned order, a few bins' keys.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

void main() {
  RasterParams p = pc.params;
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  uint lanes = gl_NumWorkGroups.x * gl_NumWorkGroups.y * 128u;
  uint listed = min(Survivors(p.survivors).count, p.survivor_capacity);
  for (uint slot = thread; slot < listed; slot += lanes)
    draw_footprint(load_survivor(p.order != 0ul ? Order(p.order).v[slot] : slot));
}
