#version 460
// Occlusion culling, after the marks (occluders.comp): the coarse level of the hiz, each of its
// tiles the farthest of the 2 x 2 marks it holds. A mark past the image's edge (an odd number of
// them across or down) counts as the farthest of all, so the tile beside it hides nothing.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/raster.glsl"

void main() {
  RasterParams p = pc.params;
  uint tile =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256u + gl_LocalInvocationID.x;
  uint across = hiz_coarse_tiles_x();
  uint down = (p.height + kHizCoarseSide - 1u) / kHizCoarseSide;
  if (tile >= across * down) return;
  uvec2 marks = uvec2(p.hiz_tiles_x, hiz_tiles_y());
  uvec2 first = uvec2(tile % across, tile / across) * 2u;
  Hiz hiz = Hiz(p.hiz);
  uint farthest = 0u;
  for (uint k = 0u; k < 4u; ++k) {
    uvec2 mark = first + uvec2(k & 1u, k >> 1u);
    farthest = max(farthest, all(lessThan(mark, marks)) ? hiz.v[mark.y * marks.x + mark.x] : ~0u);
  }
  hiz_coarse().v[tile] = farthest;
}
