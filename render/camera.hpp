// The camera model. A pinhole perspective camera given by eye, target, up and a vertical field
// of view; the horizontal extent is the vertical one times width/height. The image's right
// direction is forward x up and its up direction is right x forward (as gluLookAt). Pixel
// (column i, row j) is the ray through the pixel center (i + 0.5, j + 0.5); row 0 is the top of
// the image. All camera values are parsed and used in double precision.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>

#include "io/particles.hpp"
#include "io/sphere_extent.hpp"

namespace vki {

struct Camera {
  glm::dvec3 eye{0, 0, 0};
  glm::dvec3 target{0, 0, -1};
  glm::dvec3 up{0, 0, 1};
  double fov_y_deg = 40.0;
};

// The orthonormal basis and image-plane extents a renderer needs.
struct CameraBasis {
  glm::dvec3 right, up, forward;
  double tan_x, tan_y;  // half extents of the image plane at distance 1
                        // (square pixels: the shaders' pixel_ray and marks take them so)
};

// Throws UsageError for a degenerate camera (eye at target, up parallel to the view, bad fov).
CameraBasis camera_basis(const Camera& camera, uint32_t width, uint32_t height);

struct Bounds {
  glm::dvec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool empty = true;
};

// The box holding every valid sphere (finite center, positive finite radius), radii included.
Bounds particle_bounds(const Particles& particles);
Bounds bounds_of(const SphereExtent& extent);

enum class View { Iso, Front, Top, Side };

// `--view`: iso looks from (+x, -y, +z) towards the center, front along +y, side along -x (all
// with +z up), top along -z with +y up. The eye is placed so the bounding sphere of `bounds` fits
// the narrower field of view. An empty box is treated as the unit cube.
Camera fit_view(View view, const Bounds& bounds, uint32_t width, uint32_t height,
                double fov_y_deg = 40.0);
View parse_view(const std::string& text);

// `--camera eye=x,y,z:target=x,y,z:up=x,y,z:fov=DEG`. eye is required; target defaults to the
// center of `bounds`, up to +z, fov to 40 degrees.
Camera parse_camera(const std::string& spec, const Bounds& bounds);

}  // namespace vki
