#version 460
// Occlusion culling with the survivor list, between the first marks and the culling pass (and
// between its parts): the farthest mark over the 3 x 3 and the 5 x 5 hiz tiles around each tile,
// 16 bits of each in one word, written after the marks (common/hiz.glsl: dilated_hidden), so
// that the culling pass tests a sphere that fits one of those windows around its centre's tile
// with one load; and the farthest of those 5 x 5 words over each square of kCoarseTiles x
// kCoarseTiles tiles (the workgroup's), its coarse word, after them. Tiles of no pixel (off the
// image) hide everything, since nothing is drawn there; tiles of some pixels keep their marks. A
// workgroup dilates its 16 x 16 tiles from the 20 x 20 around them, loaded once into shared
// memory: 25 loads a tile of global memory took 0.09 ms at 4096^2 on an H200, shared memory 0.045.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 128) in;

#include "common/hiz.glsl"

const uint kSide = kCoarseTiles, kHalo = 2u, kShared = kSide + 2u * kHalo;
const uint kRowsEach = kSide * kSide / 128u;  // rows of tiles each invocation dilates
shared uint marks[kShared][kShared];
shared uint coarse_far;

void main() {
  RasterParams p = pc.params;
  uvec2 tiles = hiz_tiles();
  uvec2 groups = uvec2(coarse_across(), (tiles.y + kSide - 1u) / kSide);
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (group >= groups.x * groups.y) return;  // the whole workgroup, before its barrier
  uvec2 square = uvec2(group % groups.x, group / groups.x);
  ivec2 origin = ivec2(square * kSide) - int(kHalo);
  HizMarks hiz = HizMarks(p.hiz);
  ivec2 pixels = ivec2(p.width, p.height);
  for (uint i = gl_LocalInvocationID.x; i < kShared * kShared; i += 128u) {
    uvec2 s = uvec2(i % kShared, i / kShared);
    ivec2 at = origin + ivec2(s);
    bool drawn =
        all(greaterThanEqual(at, ivec2(0))) && all(lessThan(at * int(kHizTileSide), pixels));
    marks[s.y][s.x] = drawn ? hiz.v[hiz_word(uvec2(at))] : 0u;
  }
  if (gl_LocalInvocationID.x == 0u) coarse_far = 0u;
  barrier();
  uint words = tiles.x * tiles.y, farthest = 0u;
  [[unroll]] for (uint row = 0u; row < kRowsEach; ++row) {
    uvec2 local = uvec2(gl_LocalInvocationID.x % kSide, gl_LocalInvocationID.x / kSide) +
                  uvec2(0u, row * (128u / kSide));
    uvec2 tile = square * kSide + local;
    if (any(greaterThanEqual(tile, tiles))) continue;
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
    // 1/128, and half the bytes of the two words, which the culling pass reads at random where
    // the input is.
    hiz.v[words + hiz_word(tile)] = near >> 16u | far & 0xffff0000u;
    farthest = max(farthest, far >> 16u);
  }
  atomicMax(coarse_far, farthest);
  barrier();
  if (gl_LocalInvocationID.x == 0u) hiz.v[coarse_word(square * kSide)] = coarse_far;
}
