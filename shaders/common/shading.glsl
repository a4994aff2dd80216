// Colour and lighting formulas shared by the shaders and the CPU reference: the particle's base
// colour (uniform, by ID, or a scalar through viridis), the lighting model (flat, Lambert, Phong
// with one directional light fixed in camera space plus ambient), and the RGBA8 packing that
// becomes a key's payload.
#ifndef VKI_SHADING_GLSL
#define VKI_SHADING_GLSL
#include "shared.glsl"

VKI_SHARED_BEGIN

const uint kShadingFlat = 0u;
const uint kShadingLambert = 1u;
const uint kShadingPhong = 2u;

const uint kColorUniform = 0u;
const uint kColorId = 1u;
const uint kColorScalar = 2u;

// Polynomial fit of matplotlib's viridis (CC0, after Matt Zucker's fit); t in [0, 1].
VKI_FN vec3 viridis(float t) {
  const vec3 c0 = vec3(0.2777273272234177f, 0.005407344544966578f, 0.3340998053353061f);
  const vec3 c1 = vec3(0.1050930431085774f, 1.404613529898575f, 1.384590162594685f);
  const vec3 c2 = vec3(-0.3308618287255563f, 0.214847559468213f, 0.09509516302823659f);
  const vec3 c3 = vec3(-4.634230498983486f, -5.799100973351585f, -19.33244095627987f);
  const vec3 c4 = vec3(6.228269936347081f, 14.17993336680509f, 56.69055260068105f);
  const vec3 c5 = vec3(4.776384997670288f, -13.74514537774601f, -65.35303263337234f);
  const vec3 c6 = vec3(-5.435455855934631f, 4.645852612178535f, 26.3124352495832f);
  return c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
}

// A well-spread categorical colour per particle index: hue by the golden ratio.
VKI_FN vec3 id_color(uint index) {
  float h = fract(float(index % 100000u) * 0.6180339887f);
  vec3 k =
      clamp(abs(fract(vec3(h, h + 2.0f / 3.0f, h + 1.0f / 3.0f)) * 6.0f - 3.0f) - 1.0f, 0.0f, 1.0f);
  return mix(vec3(1.0f), k, 0.7f) * 0.95f;
}

VKI_FN vec3 unpack_rgb(uint rgba) {
  return vec3(float(rgba & 255u), float((rgba >> 8u) & 255u), float((rgba >> 16u) & 255u)) / 255.0f;
}

VKI_FN vec3 base_color(uint color_by, uint uniform_rgba, uint index, float scalar, float scalar_min,
                       float scalar_inv_range) {
  if (color_by == kColorId) return id_color(index);
  if (color_by == kColorScalar) {
    float t = (scalar - scalar_min) * scalar_inv_range;
    // NaN scalars take the low end of the map instead of an undefined colour.
    t = (t >= 0.0f) ? min(t, 1.0f) : 0.0f;
    return viridis(t);
  }
  return unpack_rgb(uniform_rgba);
}

// The light points from the upper left, behind the viewer: a direction in camera space
// (x right, y up, z forward), towards the light.
VKI_FN vec3 light_direction() { return normalize(vec3(-0.35f, 0.55f, -0.76f)); }

// Whether a sphere is large enough, relative to its distance from the eye, for float32 to
// resolve its surface normal: below 1e-5 of the distance the hit point's rounding error
// (~1e-7 of the distance) is a visible fraction of the radius, so tiny spheres are lit as if
// facing the viewer instead — the same rule on the GPU and in the reference.
VKI_FN bool normal_resolvable(float radius, float center_distance) {
  return radius >= 1.0e-5f * center_distance;
}

// normal: unit outward surface normal, view: unit direction from the eye to the hit point,
// both in camera space.
VKI_FN vec3 shade(uint shading, vec3 base, vec3 normal, vec3 view) {
  if (shading == kShadingFlat) return base;
  const float ambient = 0.25f;
  vec3 l = light_direction();
  float diffuse = max(dot(normal, l), 0.0f);
  vec3 color = base * (ambient + (1.0f - ambient) * diffuse);
  if (shading == kShadingPhong) {
    vec3 reflected = l - 2.0f * dot(l, normal) * normal;  // reflect(-l) towards the viewer side
    float specular = pow(max(dot(reflected, view), 0.0f), 32.0f);
    color += vec3(0.35f * specular);
  }
  return color;
}

VKI_FN uint pack_rgba8(vec3 color) {
  vec3 c = clamp(color, 0.0f, 1.0f) * 255.0f + 0.5f;
  return uint(c.x) | (uint(c.y) << 8u) | (uint(c.z) << 16u) | (255u << 24u);
}

VKI_SHARED_END

#endif
