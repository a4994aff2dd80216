#version 460
// Occlusion culling's marks from the frame before (RasterOptions::occluder_history): the sphere
// now at the index of the particle that the last frame showed at each hiz tile's first pixel
// (written by shade.comp), marked before the first marks' sample. In a simulation's next frame
// the particles have moved a little, so these are nearly the front the frame will show, where
// the sample is half the particles at random. The marks are this frame's spheres' own, so they
// are as safe as any: an index past the frame's particles, or a sphere that moved behind
// others, only marks less well. Once a frame, before the first chunk's sample.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/hiz.glsl"

void main() {
  RasterParams p = pc.params;
  uvec2 tiles = hiz_tiles();
  uint tile =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 128u + gl_LocalInvocationID.x;
  if (tile >= tiles.x * tiles.y) return;
  // Tiles past the image hold no pixel, so shade.comp wrote nothing there.
  if ((tile % tiles.x) * kHizTileSide >= p.width || (tile / tiles.x) * kHizTileSide >= p.height)
    return;
  uint particle = History(p.history).v[tile];
  if (particle == ~0u) return;
  RasterParams q = chunk_of(particle);
  uint index = particle - q.first_index;
  if (index >= q.count) return;
  mark_sphere(Spheres(q.spheres).s[index]);
}
