// The force kernel: each particle's half Verlet row (neighbours of higher index) and the walls;
// every pair's force is computed once and added to both particles (gravity included); force and
// torque must be zero before the launch (kick_drift clears them). Friction, damping, the
// rolling policy, moving walls and wall-load recording are template parameters, fixed per
// scene/stage on the host (force_dispatch.hpp), so the compiled loop holds only what is used.
#pragma once
#include "contact_law.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace rolldem {

// wall_load(i, w, 3) when particle i does not touch wall w.
constexpr real kNoContactZ = -1e300;

template <class ExecSpace>
struct ForceViews {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  ParticleViews<device_type> p;
  typename NeighborList<ExecSpace>::Buffers nb;
  Kokkos::View<real** [3], device_type> wall_shear;  // (n, n_walls)
  Kokkos::View<real** [3], device_type> wall_spring; // (n, n_walls) or empty
  Kokkos::View<real** [4], device_type> wall_load;   // (n, n_walls): force on the wall, contact z
  Kokkos::View<unsigned*, device_type> wall_touch; // (n): bit w = history of wall w may be non-zero
  Kokkos::View<const PairParams*, device_type> pairs;
  int n_materials;
  WallSet walls;
  Vec3 gravity;
  real dt;
  real stick_dt; // the step CDT's stick spring is sized for (Simulation::stick_dt)
  real advance;  // 1 in a step; 0 to re-evaluate the current state (histories stay, v is final)
  // Coloured launch (CPUs): the slabs of this colour are first_slab, first_slab + 3, ...
  Kokkos::View<const int*, device_type> order;       // SlabColoring::order
  Kokkos::View<const int*, device_type> slab_offset; // SlabColoring::slab_offset
  int n_slabs = 0;
  int first_slab = 0;
  KOKKOS_INLINE_FUNCTION int slab_begin(int m) const { return slab_offset(first_slab + 3 * m); }
  KOKKOS_INLINE_FUNCTION int slab_end(int m) const { return slab_offset(first_slab + 3 * m + 1); }
};

// Scatter: how the reaction on j (and the row's own sum on i) reaches memory. Plain adds where
// the launch order guarantees no two threads touch a particle (SlabColoring on CPUs), atomic
// adds where it does not (GPUs).
template <class ExecSpace, bool Friction, bool Damping, RollingModels Rolling, bool MovingWalls,
          bool Record, bool Atomic>
struct ForceKernel {
  static constexpr bool kSpring = Rolling != 0; // CDT and EPSD keep a rolling spring
  ForceViews<ExecSpace> s;

  struct PerSlab {};     // coloured launch: one work item walks one slab of the colour
  struct PerParticle {}; // atomic launch: one work item per particle
  KOKKOS_INLINE_FUNCTION void operator()(PerSlab, const int m) const {
    for (int k = s.slab_begin(m); k < s.slab_end(m); ++k)
      particle(s.order(k));
  }
  KOKKOS_INLINE_FUNCTION void operator()(PerParticle, const int i) const { particle(i); }

  KOKKOS_FORCEINLINE_FUNCTION void particle(const int i) const {
    const auto& p = s.p;
    const Vec3 xi = load3(p.x, i);
    const Vec3 vi = load3(p.v, i);
    const Vec3 wi = load3(p.omega, i);
    // v(t+dt) ~ v(t+dt/2) + dt/2 a(t): the dashpots' velocity (force_prev is read-only here).
    const real h = real(0.5) * s.dt * s.advance;
    const real dt_hist = s.dt * s.advance;
    Vec3 vi_pred = vi, wi_pred = wi;
    if constexpr (Damping) {
      vi_pred = vi + (h * p.inv_mass(i)) * load3(p.force_prev, i);
      wi_pred = wi + (h * p.inv_inertia(i)) * load3(p.torque_prev, i);
    }
    const real ri = p.radius(i);
    const real mi = p.mass(i);
    const real inv_mi = p.inv_mass(i);
    const real inv_ii = p.inv_inertia(i);
    const real ii = 1 / inv_ii;
    const int mat_i = p.material(i);
    Vec3 f = mi * s.gravity;
    Vec3 t{0, 0, 0};
    Vec3 none{0, 0, 0};

    const int row_end = s.nb.offset(i) + s.nb.count(i);
    for (int k = s.nb.offset(i); k < row_end; ++k) {
      const int j = s.nb.neighbors(k);
      const Vec3 d = load3(p.x, j) - xi;
      const real rj = p.radius(j);
      const real rsum = ri + rj;
      const real d2 = dot(d, d);
      if (d2 >= rsum * rsum) {
        if constexpr (Friction)
          store3(s.nb.shear, k, none);
        if constexpr (kSpring)
          store3(s.nb.spring, k, none);
        continue;
      }
      const real dist = math::sqrt(d2);
      ContactKinematics c{};
      c.n = (1 / dist) * d;
      c.delta = rsum - dist;
      c.lever = ri;
      // R* = ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj), I* = 1 / (1/Ii + 1/Ij) from one division
      // (divisions and square roots share one slow unit: they bound this loop).
      {
        const real sm = inv_mi + p.inv_mass(j), si = inv_ii + p.inv_inertia(j);
        const real q = 1 / (rsum * sm * si);
        c.r_eff = ri * rj * sm * si * q;
        c.m_eff = rsum * si * q;
        c.inertia_eff = rsum * sm * q;
      }
      if constexpr (kSpring) {
        const real ij = 1 / p.inv_inertia(j), mj = p.mass(j);
        const real ai = ii + mi * ri * ri, aj = ij + mj * rj * rj;
        c.inertia_roll = ai * aj / (ai + aj);
      }
      const Vec3 vj = load3(p.v, j);
      const Vec3 wj = load3(p.omega, j);
      c.dv = vi - vj;
      c.w_lever = ri * wi + rj * wj;
      c.w_rel = wi - wj;
      if constexpr (Damping) {
        const Vec3 vj_pred = vj + (h * p.inv_mass(j)) * load3(p.force_prev, j);
        const Vec3 wj_pred = wj + (h * p.inv_inertia(j)) * load3(p.torque_prev, j);
        c.dv_pred = vi_pred - vj_pred;
        c.w_lever_pred = ri * wi_pred + rj * wj_pred;
      }
      const PairParams& pp = s.pairs(mat_i * s.n_materials + p.material(j));
      Vec3 shear = Friction ? load3(s.nb.shear, k) : none;
      Vec3 spring = kSpring ? load3(s.nb.spring, k) : none;
      const ContactResult r =
          contact_force<Friction, Damping, Rolling>(pp, c, s.stick_dt, dt_hist, shear, spring);
      if constexpr (Friction)
        store3(s.nb.shear, k, shear);
      if constexpr (kSpring)
        store3(s.nb.spring, k, spring);
      f += r.force;
      // Torques: the tangential force acts at r_i n on i and, reversed, at -r_j n on j (the
      // same direction n x f_t for both); the rolling moment is equal and opposite.
      t += ri * r.n_cross_ft + r.rolling;
      add3(p.force, j, -r.force);
      add3(p.torque, j, rj * r.n_cross_ft - r.rolling);
    }

    // Wall histories are touched only for walls in contact now or at the last step (bit w of
    // wall_touch): a wall nobody touches costs the bound check and no memory traffic.
    constexpr bool kWallHistory = Friction || kSpring;
    const unsigned touched = kWallHistory ? s.wall_touch(i) : 0u;
    unsigned touching = 0;
    for (int w = 0; w < s.walls.n; ++w) {
      const WallParams& wall = s.walls.w[w];
      const real dist = dot(xi - wall.point, wall.normal);
      const unsigned bit = 1u << w;
      if (dist >= ri) { // the bound check: all a wall costs when nothing touches it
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
      touching |= bit;
      ContactKinematics c{};
      c.n = -wall.normal;
      c.delta = ri - dist;
      c.lever = ri;
      c.r_eff = ri;
      c.m_eff = mi;
      c.inertia_eff = ii;
      c.inertia_roll = ii + mi * ri * ri;
      c.dv = MovingWalls ? vi - wall.velocity : vi;
      c.w_lever = ri * wi;
      c.w_rel = wi;
      if constexpr (Damping) {
        c.dv_pred = MovingWalls ? vi_pred - wall.velocity : vi_pred;
        c.w_lever_pred = ri * wi_pred;
      }
      const PairParams& pp = s.pairs(mat_i * s.n_materials + wall.material);
      const bool had = touched & bit;
      Vec3 shear = Friction && had ? load3_hist(s.wall_shear, i, w) : none;
      Vec3 spring = kSpring && had ? load3_hist(s.wall_spring, i, w) : none;
      const ContactResult r =
          contact_force<Friction, Damping, Rolling>(pp, c, s.stick_dt, dt_hist, shear, spring);
      if constexpr (Friction)
        store3_hist(s.wall_shear, i, w, shear);
      if constexpr (kSpring)
        store3_hist(s.wall_spring, i, w, spring);
      f += r.force;
      t += ri * r.n_cross_ft + r.rolling;
      if constexpr (Record)
        record(i, w, -r.force, xi.z + ri * c.n.z);
    }
    if (kWallHistory && touching != touched)
      s.wall_touch(i) = touching;
    // Reactions from rows of lower index are already in force(i); this row's sum comes last.
    add3(p.force, i, f);
    add3(p.torque, i, t);
  }

private:
  template <class V>
  KOKKOS_FORCEINLINE_FUNCTION static void add3(const V& v, int i, Vec3 a) {
    if constexpr (Atomic) {
      Kokkos::atomic_add(&v(i, 0), a.x);
      Kokkos::atomic_add(&v(i, 1), a.y);
      Kokkos::atomic_add(&v(i, 2), a.z);
    } else {
      v(i, 0) += a.x;
      v(i, 1) += a.y;
      v(i, 2) += a.z;
    }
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

} // namespace rolldem
