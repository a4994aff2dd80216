#version 460
// Compute rasterizer, pass 1 with occlusion culling, after the hiz marks (raster_params.glsl): one
// thread per particle, in input or screen-binned order. The spheres left to draw are gathered
// in shared memory first, so that the workgroup's first threads draw them all and its last
// subgroups (or SIMD vectors) have none: threads of dropped spheres would otherwise idle beside
// their subgroup's drawing ones. Apart from rasterize_small.comp, whose pipeline a barrier
// would slow on a CPU device (lavapipe runs shaders with barriers as coroutines).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/draw_particle.glsl"

shared uint survivor_count;
shared Footprint survivors[128];

void main() {
  uint thread =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  if (gl_LocalInvocationID.x == 0u) survivor_count = 0u;
  barrier();
  Footprint f;
  if (classify_particle(thread, thread < pc.params.count, f))
    survivors[atomicAdd(survivor_count, 1u)] = f;
  barrier();
  if (gl_LocalInvocationID.x < survivor_count) draw_footprint(survivors[gl_LocalInvocationID.x]);
}
