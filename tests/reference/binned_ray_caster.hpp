// The exact reference image of reference_render() (tests/reference/ray_caster.hpp), computed fast
// enough for benchmark scenes (millions of spheres, megapixel images). Instead of testing every
// pixel against every sphere, each sphere visits only the pixels of a box that bounds its
// projection conservatively (tangent lines in double precision plus a pixel of margin; the whole
// image when the sphere reaches behind the eye plane), spheres in index order. Each pixel keeps
// the same strict nearest-wins rule over the same candidates in the same order, with the same
// double-precision entry distance and shading, so the result equals the brute-force one bit for
// bit (tests/render/test_binned_reference.cpp). Exact quality only: it is the ground truth that
// fast quality's error is measured against, so request.quality must be Quality::Exact.
#pragma once

#include "io/particles.hpp"
#include "render/frame.hpp"
#include "tests/reference/ray_caster.hpp"

namespace vki::test {

ReferenceImage binned_reference_render(const Particles& particles, const FrameRequest& request);

}  // namespace vki::test
