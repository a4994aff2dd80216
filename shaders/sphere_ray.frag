#version 460
// Graphics renderer, fragment stage: the ray through this pixel's center against the quad's
// sphere, the same formulas as the compute rasterizer (pixel_ray, ray_sphere_entry, write_key),
// so the key is the same bits. The key buffer's atomicMin defines the image; the depth attachment
// only lets hardware skip work: gl_FragDepth is the exact distance (depth_of_distance), declared
// depth_greater than the quad's lower bound, which allows early rejection of hidden fragments.
#extension GL_GOOGLE_include_directive : require

#include "common/raster.glsl"
#include "common/sphere_quads.glsl"

layout(location = 0) flat in vec4 sphere_camera;
layout(location = 1) flat in uint sphere_index;
layout(depth_greater) out float gl_FragDepth;

void main() {
  int i = int(gl_FragCoord.x), j = int(gl_FragCoord.y);
  vec3 d = pixel_ray(i, j);
  float t = ray_sphere_entry(d, sphere_camera.xyz, sphere_camera.w);
  if (t <= 0.0) discard;
  gl_FragDepth = depth_of_distance(t);
  write_key(i, j, t, d, sphere_camera.xyz, sphere_camera.w, false, sphere_index);
}
