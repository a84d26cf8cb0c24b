// Velocity Verlet for translation and rotation (spheres: isotropic inertia, so the angular
// update needs no rotation matrices). Second order for smooth forces.
//
// One pass over the particles per step: the particle launch (particle_forces.hpp) finishes step
// n with the closing kick and at once opens step n + 1 (opening kick, drift, the dashpots'
// predicted velocities) into the particle's pair_state row, the working copy the next pair
// launch reads. The particle Views keep the state at the end of each step (what outputs,
// checkpoints and the watchdog read). predict_rows does the same opening from the particle
// Views when no prediction is pending (the first step, after a checkpoint, a changed dt, a
// write to the particle Views); both use predict_row, so both give the same bits.
#pragma once
#include "pair_state.hpp"
#include "particles.hpp"

#include <limits>

namespace rolldem {

// The opening half of a step for particle i, from its state at t (x, v, w) and its force f and
// torque t at t: v(t+dt/2) = v + dt/2 a, x(t+dt) = x + dt v(t+dt/2), the same for w with T/I,
// and the dashpots' velocity v(t+dt) ~ v(t+dt/2) + dt/2 a (and w), second order in dt, into the
// row's dynamic fields. Returns |x(t+dt) - x_ref_i|^2 (x_ref: positions at the last neighbour
// build) when `check`, so the skin check costs no pass of its own. In the state scalar S: the
// drift x += dt v keeps its digits in double. h = dt / 2.
template <class Device, class S, class F, class RefView>
KOKKOS_FORCEINLINE_FUNCTION real predict_row(const PairStateView<Device, S>& row, const int i,
                                             Vec3T<S> x, Vec3T<S> v, Vec3T<S> w, Vec3T<F> f,
                                             Vec3T<F> t, const S im, const S ii, const S dt,
                                             const S h, const RefView& x_ref, const bool check) {
  using namespace pair_state;
  const S fs[3] = {static_cast<S>(f.x), static_cast<S>(f.y), static_cast<S>(f.z)};
  const S ts[3] = {static_cast<S>(t.x), static_cast<S>(t.y), static_cast<S>(t.z)};
  const S xs[3] = {x.x, x.y, x.z}, vs[3] = {v.x, v.y, v.z}, ws[3] = {w.x, w.y, w.z};
  real d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const S a = h * im * fs[d];
    const S vh = vs[d] + a;
    row(i, kV + d) = vh;
    row(i, kVDash + d) = vh + a;
    const S xn = xs[d] + dt * vh;
    row(i, kX + d) = xn;
    const S b = h * ii * ts[d];
    const S wh = ws[d] + b;
    row(i, kOmega + d) = wh;
    row(i, kOmegaDash + d) = wh + b;
    if (check)
      d2 += static_cast<real>((xn - x_ref(i, d)) * (xn - x_ref(i, d)));
  }
  return d2;
}

// The opening half of a step for every particle, from the particle Views (x, v, omega, force,
// torque at t) into complete pair_state rows (the constants too); the particle Views are not
// changed. Returns max_i |x_i(t+dt) - x_ref_i|^2 (infinity when x_ref has no rows yet: the
// caller then rebuilds the list).
template <class ExecSpace, class Device, class P, class RefView>
real predict_rows(const ParticleViews<Device, P>& p, real dt_real, const RefView& x_ref,
                  const PairStateView<Device, typename P::state>& state,
                  ExecSpace space = ExecSpace()) {
  using S = typename P::state;
  const S dt = static_cast<S>(dt_real);
  const S h = S(0.5) * dt;
  real max_d2 = 0;
  const bool check = x_ref.extent(0) == static_cast<size_t>(p.n);
  Kokkos::parallel_reduce(
      "rolldem::predict_rows", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i, real& m) {
        using namespace pair_state;
        state(i, kRadius) = p.radius(i);
        state(i, kInvMass) = p.inv_mass(i);
        state(i, kInvInertia) = p.inv_inertia(i);
        const real d2 = predict_row(state, i, load3(p.x, i), load3(p.v, i), load3(p.omega, i),
                                    load3(p.force, i), load3(p.torque, i), p.inv_mass(i),
                                    p.inv_inertia(i), dt, h, x_ref, check);
        m = d2 > m ? d2 : m;
      },
      Kokkos::Max<real>(max_d2));
  return check ? max_d2 : std::numeric_limits<real>::infinity();
}

// Commits the pending opening half to the particle Views: x = x(t+dt), v = v(t+dt/2),
// omega = omega(t+dt/2) from the rows. For list rebuilds, which bin, sort and mark near walls
// by the particle Views' positions (a few steps in a hundred).
template <class ExecSpace, class Device, class P>
void commit_prediction(const ParticleViews<Device, P>& p,
                       const PairStateView<Device, typename P::state>& state, ExecSpace space) {
  Kokkos::parallel_for(
      "rolldem::commit_prediction", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i) {
        using namespace pair_state;
        for (int d = 0; d < 3; ++d) {
          p.x(i, d) = state(i, kX + d);
          p.v(i, d) = state(i, kV + d);
          p.omega(i, d) = state(i, kOmega + d);
        }
      });
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt); same for w. `decay` = exp(-rate dt) of an optional
// background damping (1 = none): exact exponential decay, stable for any rate, and it leaves
// static equilibria unchanged (only packing stages use it). h = dt/2.
template <class S, class F>
KOKKOS_FORCEINLINE_FUNCTION Vec3T<S> closing_kick(Vec3T<S> v_half, Vec3T<F> f, real h, real inv,
                                                  real decay) {
  return static_cast<S>(decay) * (v_half + static_cast<S>(h * inv) * vec_cast<S>(f));
}

} // namespace rolldem
