// Compares a rendered frame with the reference ray caster's image under declared tolerances,
// and on failure writes NAME_actual.png, NAME_expected.png and NAME_diff.png (red: the visible
// particle differs) under the test output folder, so a failure can be looked at.
#pragma once

#include <string>

#include "io/particles.hpp"
#include "render/frame.hpp"
#include "tests/reference/ray_caster.hpp"

namespace vki::test {

struct Comparison {
  double id_mismatch_fraction = 0;      // pixels whose visible particle (or background) differs
  double max_relative_depth_error = 0;  // over pixels whose IDs agree, grazing ones excepted
  // Pixels whose ray grazes the visible sphere (clearance < kGrazing) and their worst error.
  size_t grazing_pixels = 0;
  double max_relative_depth_error_grazing = 0;
  double rgb_max_abs_error = 0;  // over pixels whose IDs agree, 0..255
  size_t pixels = 0;
};

// A ray with clearance sqrt(disc)/r below this passes within 0.5% of the radius of the tangent:
// there the entry distance is ill-conditioned in float32 (its error grows like r / sqrt(disc)).
constexpr double kGrazing = 0.1;

Comparison compare(const Frame& frame, const ReferenceImage& reference);

// A test scene: the particles and the frame asked of them, named for failure images.
struct Scene {
  std::string name;
  Particles particles;
  FrameRequest request;
};

// A request for every output (RGBA, depth, IDs) with the camera fitted to the particles.
FrameRequest full_request(const Particles& particles, uint32_t width, uint32_t height,
                          View view = View::Iso);

// Compares `frame` with the reference render of `particles` under the tolerances (IDs
// differ in < 0.1% of pixels, depth < 1e-5 relative where IDs agree — 1e-4 where the ray grazes
// the silhouette — and RGB within 2), prints the
// measured values, and on failure writes the images. Returns the comparison.
Comparison expect_matches_reference(const std::string& name, const Frame& frame,
                                    const Particles& particles, const FrameRequest& request);

// Two renders of one scene that must agree bit for bit: images, IDs and counters.
void expect_same_frame(const Frame& a, const Frame& b);

// Writes the three images for `name`; returns the folder they went to.
std::string write_failure_images(const std::string& name, const Frame& frame,
                                 const ReferenceImage& reference);

}  // namespace vki::test
