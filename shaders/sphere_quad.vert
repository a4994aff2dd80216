#version 460
// Graphics renderer, vertex stage (vertex pulling, no vertex buffers): six vertices a sphere,
// the two triangles of its pixel footprint box from sphere_footprint(), so the fragment stage
// tests exactly the pixel centers the compute rasterizer tests. Skipped, culled and splatted
// spheres give a degenerate quad; corner 0 counts them once. The quad's depth is a lower bound of
// every distance the fragment stage can find, for early depth rejection (sphere_ray.frag).
#extension GL_GOOGLE_include_directive : require

#include "common/raster.glsl"
#include "common/sphere_quads.glsl"

layout(location = 0) flat out vec4 sphere_camera;  // center in camera space, radius
layout(location = 1) flat out uint sphere_index;

// Corners of the two triangles in units of the box: x right, y down.
const vec2 kCorners[6] =
    vec2[6](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));

void main() {
  RasterParams p = pc.params;
  uint index = uint(gl_InstanceIndex) * kSpheresPerDraw + uint(gl_VertexIndex) / 6u;
  uint corner = uint(gl_VertexIndex) % 6u;
  vec4 sphere = Spheres(p.spheres).s[index];
  bool valid = sphere_valid(sphere);
  vec3 c = vec3(0.0);
  ivec4 box;
  // A splat is written here (atomicMin is idempotent, so six corners writing it cost reads only).
  bool splatted = false, drawn = false;
  bool splat_done =
      valid && p.splat_below > 0.0 && splat(camera_center(sphere), sphere.w, index, splatted);
  if (splat_done) {
    drawn = splatted;
  } else if (valid) {
    drawn = sphere_footprint(sphere, c, box);
  }
  if (corner == 0u) {
    RasterCounters counters = counter_slot(index);
    if (!valid) atomicAdd(counters.skipped, 1u);
    if (valid && !drawn) atomicAdd(counters.culled, 1u);
    if (splatted) atomicAdd(counters.splats, 1u);
  }
  sphere_camera = vec4(c, sphere.w);
  sphere_index = index;
  gl_Position = vec4(-2.0, -2.0, 0.0, 1.0);  // degenerate and off screen
  if (!drawn || splat_done) return;

  // Pixel edges around the box's centers, so no center lies on an edge of the quad.
  vec2 edge = mix(vec2(box.xy), vec2(box.zw + 1), kCorners[corner]);
  vec2 ndc = 2.0 * edge / vec2(p.width, p.height) - 1.0;
  // Every entry distance is >= |c| - r; the margin of 1e-4 |c| covers float rounding of both.
  float len = length(c);
  float nearest = max(len - sphere.w - 1e-4 * len, 0.0);
  gl_Position = vec4(ndc, depth_of_distance(nearest), 1.0);
}
