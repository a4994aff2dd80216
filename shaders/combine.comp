#version 460
// The Vulkan combine backend: dst[i] = min(dst[i], src[i]) over one region of keys — the whole
// of sort-last compositing, since a pixel key's min is the composite.
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_scalar_block_layout : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 256) in;

layout(buffer_reference, scalar, buffer_reference_align = 8) buffer Keys { uint64_t k[]; };

layout(push_constant, scalar) uniform Push {
  uint64_t dst;
  uint64_t src;
  uint count;
}
pc;

void main() {
  uint i =
      (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * 256u + gl_LocalInvocationID.x;
  if (i >= pc.count) return;
  uint64_t incoming = Keys(pc.src).k[i];
  Keys dst = Keys(pc.dst);
  if (incoming < dst.k[i]) dst.k[i] = incoming;
}
