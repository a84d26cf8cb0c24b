// Velocity Verlet for translation and rotation (spheres: isotropic inertia, so the angular
// update needs no rotation matrices). Second order for smooth forces; named kernels.
#pragma once
#include "particles.hpp"

#include <limits>

namespace rolldem {

// v(t+dt/2) = v(t) + dt/2 a(t);  x(t+dt) = x(t) + dt v(t+dt/2); same for w with T/I.
// Returns max_i |x_i - x_ref_i|^2 over the new positions (x_ref: positions at the last
// neighbour build), so the skin check costs no extra pass over the particles.
// Also clears force_prev and torque_prev (the step before last's, no longer needed): the
// caller swaps them with force/torque, and the force kernel adds into the cleared buffers.
template <class ExecSpace, class Device, class RefView>
real kick_drift(const ParticleViews<Device>& p, real dt, const RefView& x_ref,
                ExecSpace space = ExecSpace()) {
  const real h = real(0.5) * dt;
  real max_d2 = 0;
  const bool check = x_ref.extent(0) == static_cast<size_t>(p.n);
  Kokkos::parallel_reduce(
      "rolldem::kick_drift", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i, real& m) {
        const real im = p.inv_mass(i), ii = p.inv_inertia(i);
        real d2 = 0;
        for (int d = 0; d < 3; ++d) {
          const real v = p.v(i, d) + h * im * p.force(i, d);
          p.v(i, d) = v;
          const real x = p.x(i, d) + dt * v;
          p.x(i, d) = x;
          p.omega(i, d) += h * ii * p.torque(i, d);
          p.force_prev(i, d) = 0;
          p.torque_prev(i, d) = 0;
          if (check)
            d2 += (x - x_ref(i, d)) * (x - x_ref(i, d));
        }
        m = d2 > m ? d2 : m;
      },
      Kokkos::Max<real>(max_d2));
  return check ? max_d2 : std::numeric_limits<real>::infinity();
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt); same for w. `decay` = exp(-rate dt) of an optional
// background damping (1 = none): exact exponential decay, stable for any rate, and it leaves
// static equilibria unchanged (only packing stages use it).
template <class ExecSpace, class Device>
void kick(const ParticleViews<Device>& p, real dt, real decay = 1, ExecSpace space = ExecSpace()) {
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "rolldem::kick", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n), KOKKOS_LAMBDA(const int i) {
        const real im = p.inv_mass(i), ii = p.inv_inertia(i);
        for (int d = 0; d < 3; ++d) {
          p.v(i, d) = decay * (p.v(i, d) + h * im * p.force(i, d));
          p.omega(i, d) = decay * (p.omega(i, d) + h * ii * p.torque(i, d));
        }
      });
}

} // namespace rolldem
