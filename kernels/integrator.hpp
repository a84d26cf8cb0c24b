// Velocity Verlet for translation and rotation (spheres: isotropic inertia, so the angular
// update needs no rotation matrices). Second order for smooth forces; named kernels.
#pragma once
#include "particles.hpp"

namespace rolldem {

// v(t+dt/2) = v(t) + dt/2 a(t);  x(t+dt) = x(t) + dt v(t+dt/2); same for w with T/I.
template <class ExecSpace, class Device>
void kick_drift(const ParticleViews<Device>& p, real dt, ExecSpace space = ExecSpace()) {
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "rolldem::kick_drift", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i) {
        const real im = p.inv_mass(i), ii = p.inv_inertia(i);
        for (int d = 0; d < 3; ++d) {
          const real v = p.v(i, d) + h * im * p.force(i, d);
          p.v(i, d) = v;
          p.x(i, d) += dt * v;
          p.omega(i, d) += h * ii * p.torque(i, d);
        }
      });
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt); same for w.
template <class ExecSpace, class Device>
void kick(const ParticleViews<Device>& p, real dt, ExecSpace space = ExecSpace()) {
  const real h = real(0.5) * dt;
  Kokkos::parallel_for(
      "rolldem::kick", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n), KOKKOS_LAMBDA(const int i) {
        const real im = p.inv_mass(i), ii = p.inv_inertia(i);
        for (int d = 0; d < 3; ++d) {
          p.v(i, d) += h * im * p.force(i, d);
          p.omega(i, d) += h * ii * p.torque(i, d);
        }
      });
}

}  // namespace rolldem
