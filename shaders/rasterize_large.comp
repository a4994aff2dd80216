#version 460
// Compute rasterizer, pass 2: particles whose footprint exceeds large_threshold pixels. Each work
// item is kTilesPerItem tiles of one footprint, one pixel per thread per tile, so big spheres
// spread over many workgroups; particles that did not fit the item list follow, one workgroup
// striding over the whole footprint. A fixed number of workgroups loops over both lists, since
// their lengths are known only on the GPU.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/raster.glsl"

void main() {
  RasterParams p = pc.params;
  LargeTiles work = LargeTiles(p.large_tiles);
  uint items = min(work.count, p.large_tile_capacity);
  uint lane = gl_LocalInvocationID.x;
  ivec2 in_tile = ivec2(lane % kTileSide, lane / kTileSide);
  for (uint k = gl_WorkGroupID.x; k < items; k += gl_NumWorkGroups.x) {
    uvec2 item = work.item[k];
    if (item.x == kNoLargeItem) continue;
    vec4 sphere = Spheres(p.spheres).s[item.x];
    vec3 c;
    ivec4 box;
    if (!sphere_footprint(sphere, c, box)) continue;
    uvec2 tiles = footprint_tiles(box);
    uint last = min(item.y + kTilesPerItem, tiles.x * tiles.y);
    for (uint t = item.y; t < last; ++t) {
      ivec2 pixel = box.xy + ivec2(t % tiles.x, t / tiles.x) * int(kTileSide) + in_tile;
      if (pixel.x <= box.z && pixel.y <= box.w) raster_pixel(pixel.x, pixel.y, c, sphere.w, item.x);
    }
  }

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
    for (uint q = lane; q < area; q += 256u)
      raster_pixel(box.x + int(q % w), box.y + int(q / w), c, sphere.w, index);
  }
}
