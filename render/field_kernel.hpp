// Device kernels of a frame: the per-particle field value (float, SI units) computed where the
// particles live, and its min/max. Templated on the particles' DeviceType; stable Kokkos API only.
#pragma once
#include "kernels/particles.hpp"
#include "kernels/periodic_wrap.hpp"
#include "kernels/types.hpp"
#include "render/field.hpp"

#include <Kokkos_Core.hpp>

namespace rolldem::render {

template <class DeviceType>
using FieldView = Kokkos::View<float*, DeviceType>;

// min/max of x_ref(:, 2) over the first n particles (n > 0).
template <class DeviceType, class P>
Kokkos::MinMaxScalar<real> reference_height_range(const ParticleViews<DeviceType, P>& p) {
  using exec = typename ParticleViews<DeviceType, P>::vec_view::execution_space;
  auto x_ref = p.x_ref;
  Kokkos::MinMaxScalar<real> r;
  Kokkos::parallel_reduce(
      "rolldem::render::reference_height_range", Kokkos::RangePolicy<exec>(0, p.n),
      KOKKOS_LAMBDA(const int i, Kokkos::MinMaxScalar<real>& m) {
        const real z = x_ref(i, 2);
        if (z < m.min_val)
          m.min_val = z;
        if (z > m.max_val)
          m.max_val = z;
      },
      Kokkos::MinMax<real>(r));
  return r;
}

// value(i) for i < p.n; value must hold at least p.n entries. layers > 0 for Field::Layers.
// Displacements are of the unwrapped positions along the periodic axes of `box`.
template <class DeviceType, class P>
void compute_field(const ParticleViews<DeviceType, P>& p, Field field, int layers,
                   const FieldView<DeviceType>& value, const PeriodicBox& box = PeriodicBox()) {
  using exec = typename ParticleViews<DeviceType, P>::vec_view::execution_space;
  if (p.n <= 0)
    return;
  real zmin = 0, zscale = 0;
  if (field == Field::Layers) {
    const auto r = reference_height_range(p);
    zmin = r.min_val;
    zscale = r.max_val > r.min_val ? layers / (r.max_val - r.min_val) : 0;
  }
  const auto x = p.x, v = p.v, omega = p.omega, x_ref = p.x_ref;
  const auto material = p.material;
  const int top = layers - 1;
  Kokkos::parallel_for(
      "rolldem::render::field_value", Kokkos::RangePolicy<exec>(0, p.n),
      KOKKOS_LAMBDA(const int i) {
        real f = 0;
        switch (field) {
        case Field::Layers: {
          int band = static_cast<int>((x_ref(i, 2) - zmin) * zscale);
          band = band < 0 ? 0 : (band > top ? top : band);
          f = band;
          break;
        }
        case Field::Ux:
          f = unwrapped(p, box, i, 0) - x_ref(i, 0);
          break;
        case Field::Uy:
          f = unwrapped(p, box, i, 1) - x_ref(i, 1);
          break;
        case Field::Uz:
          f = unwrapped(p, box, i, 2) - x_ref(i, 2);
          break;
        case Field::U: {
          const real a = unwrapped(p, box, i, 0) - x_ref(i, 0),
                     b = unwrapped(p, box, i, 1) - x_ref(i, 1),
                     c = unwrapped(p, box, i, 2) - x_ref(i, 2);
          f = math::sqrt(a * a + b * b + c * c);
          break;
        }
        case Field::Speed:
          f = math::sqrt(v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
          break;
        case Field::Omega:
          f = math::sqrt(omega(i, 0) * omega(i, 0) + omega(i, 1) * omega(i, 1) +
                         omega(i, 2) * omega(i, 2));
          break;
        case Field::Material:
          f = material(i);
          break;
        }
        value(i) = static_cast<float>(f);
      });
}

// min/max of value(0 .. n-1) (n > 0); non-finite entries are skipped.
template <class DeviceType>
Kokkos::MinMaxScalar<float> field_range(const FieldView<DeviceType>& value, int n) {
  using exec = typename FieldView<DeviceType>::execution_space;
  Kokkos::MinMaxScalar<float> r;
  Kokkos::parallel_reduce(
      "rolldem::render::field_range", Kokkos::RangePolicy<exec>(0, n),
      KOKKOS_LAMBDA(const int i, Kokkos::MinMaxScalar<float>& m) {
        const float f = value(i);
        if (f < m.min_val)
          m.min_val = f;
        if (f > m.max_val)
          m.max_val = f;
      },
      Kokkos::MinMax<float>(r));
  return r;
}

} // namespace rolldem::render
