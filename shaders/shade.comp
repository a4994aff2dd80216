#version 460
// Deferred shading: turns the index keys pass 1 wrote (kPayloadIndex) into colour keys, one
// shading per pixel instead of one per fragment that passes the early depth test. The depth is
// kept; the payload becomes the RGBA8 of the visible particle, lit exactly as pass 1 would have
// lit it (the same functions, and a splat recognised by the same rule). pc.params is the
// frame's first chunk; a pixel finds its particle's chunk among the `chunks` that follow it.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 256) in;

#include "common/hiz.glsl"

void main() {
  RasterParams p = pc.params;
  uint64_t pixel = uint64_t(gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256ul +
                   gl_LocalInvocationID.x;
  if (pixel >= uint64_t(p.width) * p.height) return;
  Keys at = Keys(p.keys + pixel * 8ul);  // images may hold more than 2^32 key words' bytes
  uint64_t key = at.k[0];
  int i = int(pixel % p.width), j = int(pixel / p.width);
  // The occluder history: the particle seen at every pixel (none: ~0u), whose sphere
  // occluder_history.comp tests there first in the next frame.
  if (p.history != 0ul) {
    uvec2 tile = uvec2(i, j) / kHizTileSide;
    uint64_t word = uint64_t(tile.y * hiz_tiles().x + tile.x) * 4ul + (j & 1) * 2 + (i & 1);
    History(p.history + word * 4ul).v[0] = key == 0xfffffffffffffffful ? ~0u : uint(key);
  }
  if (key == 0xfffffffffffffffful) return;
  uint particle = uint(key);
  RasterParams q = chunk_of(particle);
  uint index = particle - q.first_index;
  vec4 sphere = Spheres(q.spheres).s[index];
  vec3 c = camera_center(sphere);
  float r = sphere.w;
  float t = uintBitsToFloat(uint(key >> 32));
  bool splat = splat_rule(c, r);  // a splat is lit along the ray to its center
  vec3 d = splat ? normalize(c) : pixel_ray(i, j);
  at.k[0] = (key & 0xffffffff00000000ul) | shaded_payload(q, index, t, d, c, r, splat);
}
