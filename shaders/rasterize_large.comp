#version 460
// Compute rasterizer, pass 2: particles whose footprint exceeds large_threshold pixels, one
// workgroup per particle with its threads striding over the footprint, so a sphere covering the
// whole image is spread over 256 threads instead of one. A fixed number of workgroups loops
// over the list, since its length is known only on the GPU.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/raster.glsl"

void main() {
  RasterParams p = pc.params;
  LargeList list = LargeList(p.large_list);
  uint count = list.count;
  for (uint k = gl_WorkGroupID.x; k < count; k += gl_NumWorkGroups.x) {
    uint index = list.index[k];
    vec4 sphere = Spheres(p.spheres).s[index];
    vec3 c;
    ivec4 box;
    if (!sphere_footprint(sphere, c, box)) continue;
    uint w = uint(box.z - box.x + 1);
    uint area = w * uint(box.w - box.y + 1);
    for (uint q = gl_LocalInvocationID.x; q < area; q += 256u)
      raster_pixel(box.x + int(q % w), box.y + int(q / w), c, sphere.w, index);
  }
}
