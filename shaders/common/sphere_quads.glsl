// What the graphics renderer's two stages and its host code agree on (shaders/sphere_quad.vert,
// shaders/sphere_ray.frag, render/graphics_sphere_pass.cpp): how draws are split, and how a ray
// distance becomes a value of the D32_SFLOAT depth attachment.
#ifndef VKI_SPHERE_QUADS_GLSL
#define VKI_SPHERE_QUADS_GLSL
#include "shared.glsl"

VKI_SHARED_BEGIN

// gl_VertexIndex is 32 bits: six vertices a sphere, so one draw takes at most this many spheres;
// draw k passes firstInstance = k, and the sphere is gl_InstanceIndex * kSpheresPerDraw + vertex
// / 6.
const uint kSpheresPerDraw = 1u << 28;

// A ray distance t >= 0 (finite) as window depth in [2^-64, 1): the float's bits shifted right by
// two and moved up by 63 binary orders of magnitude. Exact integer operations, so the order of
// distances is kept without any rounding (ties only within 4 ulp), whatever the scene's units.
VKI_FN float depth_of_distance(float t) {
  return uintBitsToFloat((floatBitsToUint(t) >> 2u) + 0x1f800000u);
}

VKI_SHARED_END

#endif
