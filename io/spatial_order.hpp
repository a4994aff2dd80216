// Reorders particles along a Morton (Z-order) curve of their centers, so that neighbours in
// memory are neighbours on screen: the rasterizer's threads in one subgroup then touch nearby
// pixels, which keeps key reads and atomics in cache. The order changes nothing in the image:
// each particle keeps its global index (ID images still report the input index), and ties in
// depth break on the payload, not on the order. Invalid spheres go last.
#pragma once

#include "io/particles.hpp"

namespace vki {

void sort_morton(Particles& particles);

}  // namespace vki
