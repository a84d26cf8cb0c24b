// Velocity Verlet for translation and rotation (spheres: isotropic inertia, so the angular
// update needs no rotation matrices). Second order for smooth forces. The first half is its
// own launch (kick_drift); the second half (kick_particle) runs inside the per-particle force
// launch (particle_forces.hpp), so a step has one fork-join fewer.
#pragma once
#include "pair_state.hpp"
#include "particles.hpp"

#include <limits>

namespace rolldem {

// v(t+dt/2) = v(t) + dt/2 a(t);  x(t+dt) = x(t) + dt v(t+dt/2); same for w with T/I.
// Also predicts v(t+dt) ~ v(t+dt/2) + dt/2 a(t) (and w) into v_pred, omega_pred: the dashpots'
// velocity, second order in dt.
// Returns max_i |x_i - x_ref_i|^2 over the new positions (x_ref: positions at the last
// neighbour build), so the skin check costs no extra pass over the particles. Writes the pair
// launch's record of each particle (pair_state.hpp) when `state` has its rows.
// In the precision's state scalar S (the drift x += dt v keeps its digits in double).
template <class ExecSpace, class Device, class P, class RefView>
real kick_drift(const ParticleViews<Device, P>& p, real dt_real, const RefView& x_ref,
                const PairStateView<Device, typename P::state>& state,
                ExecSpace space = ExecSpace()) {
  using S = typename P::state;
  const S dt = static_cast<S>(dt_real);
  const S h = S(0.5) * dt;
  real max_d2 = 0;
  const bool check = x_ref.extent(0) == static_cast<size_t>(p.n);
  const bool pack = state.extent(0) == static_cast<size_t>(p.n);
  Kokkos::parallel_reduce(
      "rolldem::kick_drift", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i, real& m) {
        const S im = p.inv_mass(i), ii = p.inv_inertia(i);
        real d2 = 0;
        for (int d = 0; d < 3; ++d) {
          const S a = h * im * static_cast<S>(p.force(i, d));
          const S v = p.v(i, d) + a;
          p.v(i, d) = v;
          p.v_pred(i, d) = v + a;
          const S x = p.x(i, d) + dt * v;
          p.x(i, d) = x;
          const S b = h * ii * static_cast<S>(p.torque(i, d));
          const S w = p.omega(i, d) + b;
          p.omega(i, d) = w;
          p.omega_pred(i, d) = w + b;
          if (check)
            d2 += static_cast<real>((x - x_ref(i, d)) * (x - x_ref(i, d)));
        }
        m = d2 > m ? d2 : m;
        if (pack)
          write_pair_state(state, p, i, p.v_pred, p.omega_pred);
      },
      Kokkos::Max<real>(max_d2));
  return check ? max_d2 : std::numeric_limits<real>::infinity();
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt); same for w. `decay` = exp(-rate dt) of an optional
// background damping (1 = none): exact exponential decay, stable for any rate, and it leaves
// static equilibria unchanged (only packing stages use it). h = dt/2.
template <class Device, class P, class F>
KOKKOS_FORCEINLINE_FUNCTION void kick_particle(const ParticleViews<Device, P>& p, int i, Vec3T<F> f,
                                               Vec3T<F> t, real h, real decay) {
  using S = typename P::state;
  const real im = p.inv_mass(i), ii = p.inv_inertia(i);
  store3(p.v, i, static_cast<S>(decay) * (load3(p.v, i) + static_cast<S>(h * im) * vec_cast<S>(f)));
  store3(p.omega, i,
         static_cast<S>(decay) * (load3(p.omega, i) + static_cast<S>(h * ii) * vec_cast<S>(t)));
}

} // namespace rolldem
