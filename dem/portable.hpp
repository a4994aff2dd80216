// What lets the force and integration code compile both here and, unchanged, in a CUDA backend:
// the host/device qualifier and a small 3-vector with the operations the contact model uses.
#pragma once

#include <cmath>

#if defined(__CUDACC__)
#define VKI_DEM_HD __host__ __device__
#else
#define VKI_DEM_HD
#endif

namespace vki::dem {

struct Vec3 {
  double x, y, z;
};

VKI_DEM_HD inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
VKI_DEM_HD inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
VKI_DEM_HD inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
VKI_DEM_HD inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
VKI_DEM_HD inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
VKI_DEM_HD inline double length(Vec3 a) { return sqrt(dot(a, a)); }

}  // namespace vki::dem
