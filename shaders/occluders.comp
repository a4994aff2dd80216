#version 460
// Occlusion culling, its first pass (raster_params.glsl): the hiz marks (common/hiz.glsl) of every
// particle where pass 1 draws the spheres it keeps in place (rasterize_occluded.comp), or of a
// sample where pass 1 marks too, as its list's are tested again (rasterize_occluded_list.comp):
// there the sample gives the first spheres of pass 1 most of the image's occluders, so that few
// of them are kept only to be dropped by the test again. The sample is runs of kMarkedRun
// consecutive particles (128 bytes of spheres, whole cache lines) every kMarkedRunsEvery runs:
// input in cell order (Morton) is sampled over all of space, and a fraction of the bytes is read.
// The marks do not depend on the particles' order.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/hiz.glsl"

layout(constant_id = 5) const uint kMarkedRunsEvery = 1u;

void main() {
  RasterParams p = pc.params;
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  uint index = (thread / kMarkedRun) * kMarkedRun * kMarkedRunsEvery + thread % kMarkedRun;
  if (index >= p.count) return;
  mark_sphere(Spheres(p.spheres).s[index]);
}
