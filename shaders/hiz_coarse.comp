#version 460
// Occlusion culling on GPUs where asked for (RasterOptions::coarse_hiz_side), after the first
// marks (occluders.comp) and between the parts of pass 1: the coarse level it tests before the
// marks (common/hiz.glsl), each of its tiles the farthest mark within it, in blocks of 2 x 2
// tiles like the marks. A mark past the image's edge, or of a tile that holds part of a pixel
// row or column only, was never lowered, so a tile at the edge hides nothing. Later marks only
// lower the marks, so the level stays a bound for the rest of the frame.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/hiz.glsl"

void main() {
  RasterParams p = pc.params;
  uint tile =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256u + gl_LocalInvocationID.x;
  uint side = 1u << p.coarse_shift;
  uvec2 tiles = (uvec2(p.width, p.height) + side - 1u) / side;
  if (tile >= tiles.x * tiles.y) return;
  uvec2 at = uvec2(tile % tiles.x, tile / tiles.x);
  // The marks' blocks inside the tile, those of the image.
  uint per = side / kHizBlockSide;
  uvec2 blocks = (uvec2(p.width, p.height) + kHizBlockSide - 1u) / kHizBlockSide;
  uvec2 first = at * per, last = min(first + per, blocks) - 1u;
  uint farthest = 0u;
  for (uint y = first.y; y <= last.y; ++y) {
    for (uint x = first.x; x <= last.x; ++x) {
      uvec4 marks = HizBlocks(p.hiz).b[y * p.hiz_blocks_x + x];
      farthest = max(farthest, max(max(marks.x, marks.y), max(marks.z, marks.w)));
    }
  }
  HizMarks(p.hiz_coarse).v[hiz_word(p.coarse_blocks_x, at)] = farthest;
}
