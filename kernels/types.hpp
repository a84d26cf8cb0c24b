// Basic numeric types and small vector helpers usable inside Kokkos kernels.
#pragma once
#include <Kokkos_Core.hpp>
#include <cmath>
#include <type_traits>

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
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T min(T a, T b) {
  return b < a ? b : a;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T max(T a, T b) {
  return a < b ? b : a;
}
} // namespace math

// The scalar of an expression as a non-deduced parameter: `2 * v` and `dt * v` take the vector's
// scalar type (a float vector stays float).
template <class T>
struct scalar_of {
  using type = T;
};
template <class T>
using scalar_t = typename scalar_of<T>::type;

//! A 3-vector of T: Vec3 (double) on the host and in state arithmetic; Vec3T<float> in the
//! contact law of the mixed and float precisions (kernels/precision.hpp).
template <class T>
struct Vec3T {
  T x, y, z;
};
using Vec3 = Vec3T<real>;

//! The same vector in another scalar type (explicit: precision changes are never silent).
template <class U, class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<U> vec_cast(Vec3T<T> a) {
  return {static_cast<U>(a.x), static_cast<U>(a.y), static_cast<U>(a.z)};
}

template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> operator+(Vec3T<T> a, Vec3T<T> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> operator-(Vec3T<T> a, Vec3T<T> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> operator-(Vec3T<T> a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> operator*(scalar_t<T> s, Vec3T<T> a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> operator*(Vec3T<T> a, scalar_t<T> s) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T>& operator+=(Vec3T<T>& a, Vec3T<T> b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T dot(Vec3T<T> a, Vec3T<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> cross(Vec3T<T> a, Vec3T<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
KOKKOS_FORCEINLINE_FUNCTION T norm(Vec3T<T> a) {
  return math::sqrt(dot(a, a));
}
// c ? a : b per component: branch-free kernels select instead of branching (blend on SIMD).
template <class T>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> select(bool c, Vec3T<T> a, Vec3T<T> b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

// Row access for N x 3 Views (any layout), in the View's own scalar type.
template <class View>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<typename View::non_const_value_type> load3(const View& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}
template <class View, class T>
KOKKOS_FORCEINLINE_FUNCTION void store3(const View& v, int i, Vec3T<T> a) {
  static_assert(std::is_same_v<typename View::non_const_value_type, T>,
                "store3: convert with vec_cast first");
  v(i, 0) = a.x;
  v(i, 1) = a.y;
  v(i, 2) = a.z;
}

} // namespace rolldem
