// Compares a rendered frame with the reference ray caster's image under declared tolerances,
// and on failure writes NAME_actual.png, NAME_expected.png and NAME_diff.png (red: the visible
// particle differs) under the test output folder, so a failure can be looked at.
#pragma once

#include <string>

#include "render/frame.hpp"
#include "tests/reference/ray_caster.hpp"

namespace vki::test {

struct Comparison {
  double id_mismatch_fraction = 0;      // pixels whose visible particle (or background) differs
  double max_relative_depth_error = 0;  // over pixels whose IDs agree
  double rgb_max_abs_error = 0;         // over pixels whose IDs agree, 0..255
  size_t pixels = 0;
};

Comparison compare(const Frame& frame, const ReferenceImage& reference);

// Writes the three images for `name`; returns the folder they went to.
std::string write_failure_images(const std::string& name, const Frame& frame,
                                 const ReferenceImage& reference);

}  // namespace vki::test
