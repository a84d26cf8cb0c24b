// Basic numeric types and small vector helpers usable inside Kokkos kernels.
#pragma once
#include <Kokkos_Core.hpp>
#include <cmath>

namespace rolldem {

using real = double; // double precision by default (see docs/design.md)

// Device-callable math: Kokkos moved these from Kokkos::Experimental to Kokkos in 3.7.
namespace math {
#if KOKKOS_VERSION >= 30700
using Kokkos::sqrt;
#else
using Kokkos::Experimental::sqrt;
#endif
// Plain comparisons: the library fmin/fmax are not inlined without -ffast-math (and their NaN
// handling is not wanted: a NaN must propagate to the run-time guard).
KOKKOS_FORCEINLINE_FUNCTION real min(real a, real b) {
  return b < a ? b : a;
}
KOKKOS_FORCEINLINE_FUNCTION real max(real a, real b) {
  return a < b ? b : a;
}
} // namespace math

struct Vec3 {
  real x, y, z;
};

KOKKOS_FORCEINLINE_FUNCTION Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(real s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(Vec3 a, real s) {
  return {s * a.x, s * a.y, s * a.z};
}
KOKKOS_FORCEINLINE_FUNCTION Vec3& operator+=(Vec3& a, Vec3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
KOKKOS_FORCEINLINE_FUNCTION real dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
KOKKOS_FORCEINLINE_FUNCTION Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
KOKKOS_FORCEINLINE_FUNCTION real norm(Vec3 a) {
  return math::sqrt(dot(a, a));
}
// c ? a : b per component: branch-free kernels select instead of branching (blend on SIMD).
KOKKOS_FORCEINLINE_FUNCTION Vec3 select(bool c, Vec3 a, Vec3 b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

// Row access for N x 3 Views (any layout).
template <class View>
KOKKOS_FORCEINLINE_FUNCTION Vec3 load3(const View& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}
template <class View>
KOKKOS_FORCEINLINE_FUNCTION void store3(const View& v, int i, Vec3 a) {
  v(i, 0) = a.x;
  v(i, 1) = a.y;
  v(i, 2) = a.z;
}

} // namespace rolldem
