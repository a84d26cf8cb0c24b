// The particle launch: each particle sums the pair launch's results of its slots in one fixed
// order (its row, then its column: contact_index.hpp), adds gravity and its wall contacts,
// stores force and torque, and in a step finishes velocity Verlet (closing_kick) and opens the
// next step into its pair_state row (predict_row, integrator.hpp): one pass over the particles
// per step. The kinematics (x, v, omega, the dashpots' velocities) come from that row.
// No particle writes another's memory: no colouring, no atomics, the same sums on every backend.
// Walls: only those within r + skin at the last list build are tested (wall_near); walls with
// neither friction nor rolling for any material run the normal force only and keep no history.
#pragma once
#include "force_views.hpp"
#include "integrator.hpp"

namespace rolldem {

// P: the precision; sums and wall contacts in its force scalar F, the wall geometry in double
// (walls are a few contacts; their planes are double on every precision).
template <class ExecSpace, class P, bool Friction, bool Damping, RollingModels Rolling,
          bool MovingWalls, bool Record, class Law = HertzLaw>
struct ParticleForceKernel {
  using F = typename P::force;
  using Vec3 = Vec3T<F>;
  static constexpr bool kSpring = Rolling != 0;
  static constexpr bool kWallHistory = Friction || kSpring;
  ForceViews<ExecSpace, P> s;

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const { particle(i); }

  // Returns |x_i(t+2dt) - x_build_i|^2 of the next step's opening when s.predict, else 0.
  KOKKOS_FORCEINLINE_FUNCTION real particle(const int i) const {
    using namespace pair_state;
    using S = typename P::state;
    const auto& p = s.p;
    const F ri = static_cast<F>(p.radius(i));
    Vec3 f = vec_cast<F>(static_cast<real>(p.mass(i)) * s.gravity);
    Vec3 t{0, 0, 0};
    // The row: contacts with higher indices, as the pair launch saw them (from i).
    for (int k = s.nb.offset(i), end = k + s.nb.count(i); k < end; ++k) {
      f += load3(s.slot.force, k);
      if constexpr (Friction)
        t += ri * load3(s.slot.n_cross_ft, k);
      if constexpr (kSpring)
        t += load3(s.slot.rolling, k);
    }
    // The column: contacts with lower indices, seen from the other body, so reversed: the
    // friction torque acts at -r_i n with the reversed force (the same n x f_t), the rolling
    // moment is opposite.
    for (int c = s.index.col_offset(i), end = s.index.col_offset(i + 1); c < end; ++c) {
      const int k = s.index.col_slot(c);
      f = f - load3(s.slot.force, k);
      if constexpr (Friction)
        t += ri * load3(s.slot.n_cross_ft, k);
      if constexpr (kSpring)
        t = t - load3(s.slot.rolling, k);
    }
    const Vec3T<S> x = row3(i, kX), v = row3(i, kV), w = row3(i, kOmega);
    wall_contacts(i, x, v, w, f, t);
    store3(p.force, i, f);
    store3(p.torque, i, t);
    if (!s.kick)
      return 0;
    // Every slot that reads row i has run (the blocked launch's schedule: force_dispatch.hpp),
    // so the row can take the next step's opening.
    const Vec3T<S> v1 = closing_kick(v, f, s.half_dt, p.inv_mass(i), s.decay);
    const Vec3T<S> w1 = closing_kick(w, t, s.half_dt, p.inv_inertia(i), s.decay);
    store3(p.x, i, x);
    store3(p.v, i, v1);
    store3(p.omega, i, w1);
    if (!s.predict)
      return 0;
    return predict_row(s.state, i, x, v1, w1, f, t, p.inv_mass(i), p.inv_inertia(i), s.dt,
                       S(0.5) * s.dt, s.x_build, true);
  }

private:
  KOKKOS_FORCEINLINE_FUNCTION Vec3T<typename P::state> row3(const int i, const int field) const {
    return {s.state(i, field), s.state(i, field + 1), s.state(i, field + 2)};
  }

  // x, v, spin: particle i's position, velocity and spin as the contacts see them (its row).
  template <class S>
  KOKKOS_FORCEINLINE_FUNCTION void wall_contacts(const int i, const Vec3T<S> x, const Vec3T<S> v,
                                                 const Vec3T<S> spin, Vec3& f, Vec3& t) const {
    const unsigned near = s.wall_near(i);
    if (!Record && near == 0)
      return; // interior particles: the common case
    const auto& p = s.p;
    const rolldem::Vec3 xi = vec_cast<real>(x);
    const real ri = p.radius(i);
    const F ri_f = static_cast<F>(ri);
    const Vec3 none{0, 0, 0};
    // Wall histories are touched only for walls in contact now or at the last step (bit w of
    // wall_touch).
    const unsigned touched = kWallHistory ? s.wall_touch(i) : 0u;
    unsigned touching = 0;
    for (int w = 0; w < s.walls.n; ++w) {
      const WallParams& wall = s.walls.w[w];
      const unsigned bit = 1u << w;
      const real dist = dot(xi - wall.point, wall.normal);
      if (!(near & bit) || dist >= ri) {
        if (kWallHistory && (touched & bit)) {
          if constexpr (Friction)
            store3_hist(s.wall_shear, i, w, none);
          if constexpr (kSpring)
            store3_hist(s.wall_spring, i, w, none);
        }
        if constexpr (Record)
          record(i, w, none, kNoContactZ);
        continue;
      }
      const F mi = static_cast<F>(p.mass(i)), ii = static_cast<F>(1 / p.inv_inertia(i));
      ContactKinematicsT<F> c{};
      c.n = vec_cast<F>(-wall.normal);
      c.delta = static_cast<F>(ri - dist);
      c.lever = ri_f;
      c.r_eff = ri_f;
      c.m_eff = mi;
      c.inertia_eff = ii;
      c.inertia_roll = F(3.5) * ii; // I + m r^2 for a solid sphere
      const rolldem::Vec3 vi = vec_cast<real>(v);
      const Vec3 wi = vec_cast<F>(spin);
      c.dv = vec_cast<F>(MovingWalls ? vi - wall.velocity : vi);
      c.w_lever = ri_f * wi;
      c.w_rel = wi;
      if constexpr (Damping) {
        const rolldem::Vec3 vp = vec_cast<real>(row3(i, pair_state::kVDash));
        c.dv_pred = vec_cast<F>(MovingWalls ? vp - wall.velocity : vp);
        c.w_lever_pred = ri_f * vec_cast<F>(row3(i, pair_state::kOmegaDash));
      }
      const PairParamsT<F>& pp = s.pairs(p.material(i) * s.n_materials + wall.material);
      ContactResultT<F> r;
      if (kWallHistory && (s.wall_tangential & bit)) {
        touching |= bit;
        const bool had = touched & bit;
        Vec3 shear = Friction && had ? load3_hist(s.wall_shear, i, w) : none;
        Vec3 spring = kSpring && had ? load3_hist(s.wall_spring, i, w) : none;
        r = contact_force<Friction, Damping, Rolling, Law>(pp, c, s.k, shear, spring);
        if constexpr (Friction)
          store3_hist(s.wall_shear, i, w, shear);
        if constexpr (kSpring)
          store3_hist(s.wall_spring, i, w, spring);
      } else { // frictionless, rolling-free wall: normal force only, no history
        Vec3 shear = none, spring = none;
        r = contact_force<false, Damping, kNoRolling, Law>(pp, c, s.k, shear, spring);
      }
      f += r.force;
      t += ri_f * r.n_cross_ft + r.rolling;
      if constexpr (Record)
        record(i, w, -r.force, xi.z - ri * wall.normal.z);
    }
    if (kWallHistory && touching != touched)
      s.wall_touch(i) = touching;
  }

  template <class H>
  KOKKOS_FORCEINLINE_FUNCTION static Vec3 load3_hist(const H& h, int i, int k) {
    return {h(i, k, 0), h(i, k, 1), h(i, k, 2)};
  }
  template <class H>
  KOKKOS_FORCEINLINE_FUNCTION static void store3_hist(const H& h, int i, int k, Vec3 a) {
    h(i, k, 0) = a.x;
    h(i, k, 1) = a.y;
    h(i, k, 2) = a.z;
  }
  KOKKOS_INLINE_FUNCTION void record(int i, int w, Vec3 f_on_wall, real z) const {
    s.wall_load(i, w, 0) = f_on_wall.x;
    s.wall_load(i, w, 1) = f_on_wall.y;
    s.wall_load(i, w, 2) = f_on_wall.z;
    s.wall_load(i, w, 3) = z;
  }
};

// Bit w of near(i): particle i is within r_i + skin of wall w. Valid until either has moved
// half the skin (Simulation rebuilds the list then; walls are checked too).
template <class ExecSpace, class Device, class P>
void mark_near_walls(const ParticleViews<Device, P>& p, const WallSet& walls, real skin,
                     const Kokkos::View<unsigned*, Device>& near, ExecSpace space) {
  Kokkos::parallel_for(
      "rolldem::near_walls", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i) {
        const Vec3 xi = vec_cast<real>(load3(p.x, i));
        const real reach = p.radius(i) + skin;
        unsigned bits = 0;
        for (int w = 0; w < walls.n; ++w)
          bits |= dot(xi - walls.w[w].point, walls.w[w].normal) < reach ? 1u << w : 0u;
        // A fixed particle (inverse mass 0) meets no wall: it would move nothing, and its
        // infinite inertia has no place in the wall law.
        near(i) = p.inv_mass(i) == 0 ? 0u : bits;
      });
}

} // namespace rolldem
