#version 460
// Occlusion culling, between pass 1's sample and its rest (raster_params.glsl): the farthest key
// depth of each kHizTileSide x kHizTileSide tile of the image. An empty pixel's key (all ones)
// counts as the farthest of all, so a tile with one never hides a sphere.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/raster.glsl"

void main() {
  RasterParams p = pc.params;
  uint tile =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256u + gl_LocalInvocationID.x;
  uint tiles_y = (p.height + kHizTileSide - 1u) / kHizTileSide;
  if (tile >= p.hiz_tiles_x * tiles_y) return;
  uint x0 = (tile % p.hiz_tiles_x) * kHizTileSide, y0 = (tile / p.hiz_tiles_x) * kHizTileSide;
  uint farthest = 0u;
  for (uint y = y0; y < min(y0 + kHizTileSide, p.height); ++y) {
    Keys row = key_row(y);
    for (uint x = x0; x < min(x0 + kHizTileSide, p.width); ++x)
      farthest = max(farthest, uint(row.k[x] >> 32));
  }
  Hiz(p.hiz).v[tile] = farthest;
}
