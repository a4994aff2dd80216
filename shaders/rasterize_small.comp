#version 460
// Compute rasterizer, pass 1: one thread per particle. Skips invalid particles, culls those that
// cover no pixel center, draws footprints of up to large_threshold pixels itself, and appends
// bigger ones to the large list for pass 2 (rasterize_large.comp).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = 128) in;

#include "common/raster.glsl"

void main() {
  RasterParams p = pc.params;
  uint index =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  bool in_range = index < p.count;
  vec4 sphere = in_range ? Spheres(p.spheres).s[index] : vec4(0.0);
  bool valid = in_range && finite(sphere.x) && finite(sphere.y) && finite(sphere.z) &&
               finite(sphere.w) && sphere.w > 0.0;
  vec3 c;
  ivec4 box;
  bool drawn = valid && sphere_footprint(sphere, c, box);
  uint area = drawn ? uint(box.z - box.x + 1) * uint(box.w - box.y + 1) : 0u;
  bool large = drawn && area > p.large_threshold;

  // Count per subgroup, one atomic each, while control flow is still uniform.
  uint skipped = subgroupBallotBitCount(subgroupBallot(in_range && !valid));
  uint culled = subgroupBallotBitCount(subgroupBallot(valid && !drawn));
  uint larges = subgroupBallotBitCount(subgroupBallot(large));
  if (subgroupElect()) {
    RasterCounters counters = RasterCounters(p.counters);
    if (skipped > 0u) atomicAdd(counters.skipped, skipped);
    if (culled > 0u) atomicAdd(counters.culled, culled);
    if (larges > 0u) atomicAdd(counters.large, larges);
  }

  if (!drawn) return;
  if (large) {
    LargeList list = LargeList(p.large_list);
    list.index[atomicAdd(list.count, 1u)] = index;
    return;
  }
  for (int j = box.y; j <= box.w; ++j)
    for (int i = box.x; i <= box.z; ++i) raster_pixel(i, j, c, sphere.w, index);
}
