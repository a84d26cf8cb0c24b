// What the force launches read of a particle, packed in one row of kPairStateWidth reals (three
// cache lines): a lane's gathers for particle j then touch 3 lines instead of the 8 of the
// separate field Views (x, v, omega, the dashpot velocities, radius, 1/m, 1/I). In a step the
// row is the particle's working state: x(t+dt), v(t+dt/2), omega(t+dt/2) and the dashpots'
// predicted velocities, written by the previous step's particle launch (or predict_rows:
// integrator.hpp); to re-evaluate the current state, pack_pair_state writes it from the fields.
#pragma once
#include "particles.hpp"

namespace rolldem {

namespace pair_state {
constexpr int kX = 0, kRadius = 3, kV = 4, kInvMass = 7, kOmega = 8, kInvInertia = 11, kVDash = 12,
              kOmegaDash = 15;
constexpr int kWidth = 24; // 18 used; padded to whole cache lines
} // namespace pair_state

//! Rows in the precision's state scalar S (positions must keep it: the overlap is a small
//! difference of two of them).
template <class Device, class S = real>
using PairStateView = Kokkos::View<S * [pair_state::kWidth], Kokkos::LayoutRight, Device>;

//! Row i of the record from the particle fields; v_dash, omega_dash: the dashpots' velocities.
template <class Device, class P, class VecView>
KOKKOS_FORCEINLINE_FUNCTION void write_pair_state(const PairStateView<Device, typename P::state>& s,
                                                  const ParticleViews<Device, P>& p, int i,
                                                  const VecView& v_dash,
                                                  const VecView& omega_dash) {
  using namespace pair_state;
  for (int d = 0; d < 3; ++d) {
    s(i, kX + d) = p.x(i, d);
    s(i, kV + d) = p.v(i, d);
    s(i, kOmega + d) = p.omega(i, d);
    s(i, kVDash + d) = v_dash(i, d);
    s(i, kOmegaDash + d) = omega_dash(i, d);
  }
  s(i, kRadius) = p.radius(i);
  s(i, kInvMass) = p.inv_mass(i);
  s(i, kInvInertia) = p.inv_inertia(i);
}

template <class ExecSpace, class Device, class P, class VecView>
void pack_pair_state(const PairStateView<Device, typename P::state>& s,
                     const ParticleViews<Device, P>& p, const VecView& v_dash,
                     const VecView& omega_dash, ExecSpace space) {
  Kokkos::parallel_for(
      "rolldem::pack_pair_state", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i) { write_pair_state(s, p, i, v_dash, omega_dash); });
}

} // namespace rolldem
