#version 460
// Turns colour keys into the delivered image: RGBA8 (background where no particle is), and,
// when asked for, the float32 depth (ray distance, +inf for background).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 256) in;

layout(buffer_reference, scalar, buffer_reference_align = 8) readonly buffer Keys { uint64_t k[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) writeonly buffer Words { uint w[]; };

layout(push_constant, scalar) uniform Push {
  uint64_t keys;
  uint64_t rgba;   // uint per pixel, or 0
  uint64_t depth;  // float per pixel, or 0
  uint pixels;
  uint background_rgba;
}
pc;

void main() {
  uint pixel =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256u + gl_LocalInvocationID.x;
  if (pixel >= pc.pixels) return;
  uint64_t key = Keys(pc.keys).k[pixel];
  bool background = key == 0xfffffffffffffffful;
  if (pc.rgba != 0ul) Words(pc.rgba).w[pixel] = background ? pc.background_rgba : uint(key);
  if (pc.depth != 0ul) Words(pc.depth).w[pixel] = background ? 0x7f800000u : uint(key >> 32);
}
