#version 460
// Occlusion culling with the survivor list, between the first marks and the culling pass (and
// between its parts): the farthest mark over the 3 x 3 and the 5 x 5 hiz tiles around each tile,
// 16 bits of each in one word, written after the marks (common/hiz.glsl: dilated_hidden), so
// that the culling pass tests a sphere that fits one of those windows around its centre's tile
// with one load. Tiles of no pixel (off the image) hide everything, since nothing is drawn
// there; tiles of some pixels keep their marks. A workgroup dilates 16 x 8 tiles from the
// 20 x 12 around them, loaded once into shared memory: 25 loads a tile of global memory took
// 0.09 ms at 4096^2 on an H200, shared memory 0.045.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/hiz.glsl"

const uint kAcross = 16u, kDown = 8u, kHalo = 2u;
const uint kSharedAcross = kAcross + 2u * kHalo, kSharedDown = kDown + 2u * kHalo;
shared uint marks[kSharedDown][kSharedAcross];

void main() {
  RasterParams p = pc.params;
  uvec2 tiles = hiz_tiles();
  uvec2 groups = (tiles + uvec2(kAcross, kDown) - 1u) / uvec2(kAcross, kDown);
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (group >= groups.x * groups.y) return;  // the whole workgroup, before its barrier
  ivec2 origin = ivec2(group % groups.x, group / groups.x) * ivec2(kAcross, kDown) - int(kHalo);
  HizMarks hiz = HizMarks(p.hiz);
  ivec2 pixels = ivec2(p.width, p.height);
  for (uint i = gl_LocalInvocationID.x; i < kSharedAcross * kSharedDown; i += 128u) {
    uvec2 s = uvec2(i % kSharedAcross, i / kSharedAcross);
    ivec2 at = origin + ivec2(s);
    bool drawn =
        all(greaterThanEqual(at, ivec2(0))) && all(lessThan(at * int(kHizTileSide), pixels));
    marks[s.y][s.x] = drawn ? hiz.v[hiz_word(uvec2(at))] : 0u;
  }
  barrier();
  uvec2 local = uvec2(gl_LocalInvocationID.x % kAcross, gl_LocalInvocationID.x / kAcross);
  ivec2 tile = origin + int(kHalo) + ivec2(local);
  if (any(greaterThanEqual(tile, ivec2(tiles)))) return;
  uint near = 0u, far = 0u;
  [[unroll]] for (uint dy = 0u; dy < 5u; ++dy) {
    [[unroll]] for (uint dx = 0u; dx < 5u; ++dx) {
      uint mark = marks[local.y + dy][local.x + dx];
      far = max(far, mark);
      if (dx >= 1u && dx <= 3u && dy >= 1u && dy <= 3u) near = max(near, mark);
    }
  }
  // Both in one word, their top 16 bits each (the float's sign, exponent and 7 bits of its
  // mantissa; no mark stays 0xffff, beyond every depth): a test as safe, a relative step of
  // 1/128, and half the bytes of the two words, which the culling pass reads at random where the
  // input is.
  uint word = hiz_word(uvec2(tile)), words = tiles.x * tiles.y;
  hiz.v[words + word] = near >> 16u | far & 0xffff0000u;
}
