#version 460
// Compute rasterizer, pass 1: one thread per particle, in input or screen-binned order
// (common/draw_particle.glsl); with occlusion culling, rasterize_occluded.comp instead
// (raster_params.glsl).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  draw_particle(thread, thread < pc.params.count);
}
