#version 460
// Compute rasterizer, pass 1: one thread per particle, in input or screen-binned order
// (common/draw_particle.glsl); with occlusion culling, the sample of the particles
// (raster_params.glsl; rasterize_occluded.comp draws the rest).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  uint count = pc.params.count, stride = kOcclusionSampleStride;
  if (pc.params.occlusion_pass == kOcclusionSample) {
    uint samples = count / stride + (count % stride != 0u ? 1u : 0u);
    draw_particle(thread * stride, thread < samples);
  } else {
    draw_particle(thread, thread < count);
  }
}
