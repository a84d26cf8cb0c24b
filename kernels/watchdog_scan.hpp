// The run-time watchdog's one pass over the particles (a single parallel_reduce): the first
// particle with a non-finite position, velocity, angular velocity, force or torque; the deepest
// contact relative to the smaller radius (Verlet rows and walls); the particle farthest outside
// the domain; and the energies the kinetic-energy guard balances (kinetic, gravitational,
// Hertz elastic) with the normal force on each wall. The rules that judge it: watchdog.hpp.
#pragma once
#include "neighbor_list.hpp"
#include "pair_params.hpp"
#include "particles.hpp"
#include "periodic_wrap.hpp"
#include "walls.hpp"

namespace rolldem {

// What a non-finite value was found in (order of the check).
enum WatchQuantity : int {
  kWatchPosition = 0,
  kWatchVelocity,
  kWatchAngularVelocity,
  kWatchForce,
  kWatchTorque
};

struct WatchScan {
  // First (lowest index) particle holding a non-finite value; -1 if none.
  int nonfinite = -1;
  int nonfinite_quantity = 0;  // WatchQuantity
  int nonfinite_component = 0; // 0, 1, 2 = x, y, z
  real nonfinite_value = 0;
  // Deepest overlap: (r_i + r_j - |x_i - x_j|) / min(r_i, r_j), walls (r_i - distance) / r_i.
  real overlap = 0;       // fraction; 0 if nothing touches
  real overlap_depth = 0; // m
  real overlap_speed = 0; // normal approach speed of that contact, m/s (> 0 approaching)
  int overlap_i = -1;
  int overlap_j = -1; // particle index, or -1 - w for wall w
  // Farthest outside the domain box (m beyond its nearest face); -1 if every particle is inside.
  real outside = 0;
  int outside_i = -1;
  // Fastest particle (translational speed).
  real max_speed = 0;
  int fastest = -1;
  // Energies [J]: kinetic (translational + rotational), gravitational -sum m g.x, Hertz elastic
  // sum 2/5 k delta^(5/2) (k = 4/3 E* sqrt(R*)), and the rounding scale sum m |g| |x| of the
  // gravitational term.
  real kinetic = 0, potential = 0, elastic = 0, potential_scale = 0;
  // Sum of the Hertz (elastic) normal forces on each wall [N].
  real wall_force[kMaxWalls] = {};
};

template <class ExecSpace, class P = DoublePrecision>
struct WatchdogScanFunctor {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using value_type = WatchScan;
  using S = typename P::state;

  ParticleViews<device_type, P> p; // read in double whatever the precision
  typename NeighborList<ExecSpace, P>::Buffers nb;
  Kokkos::View<const PairParams*, device_type> pairs;
  int n_materials;
  WallSet walls;
  Vec3 gravity;
  Vec3 lo, hi;        // domain box
  PeriodicBox box{};  // periodic axes: no domain faces along them; images in the list's slots
  bool hooke = false; // the table's law: Hooke's elastic energy 1/2 kn delta^2, not Hertz's

  KOKKOS_INLINE_FUNCTION static bool finite(real a) { return a - a == 0; } // false for nan, inf

  KOKKOS_INLINE_FUNCTION void operator()(const int i, value_type& s) const {
    if (s.nonfinite < 0 || i < s.nonfinite) {
      int q = kWatchPosition, d = first_nonfinite(p.x, i);
      if (d < 0)
        d = first_nonfinite(p.v, i), q = kWatchVelocity;
      if (d < 0)
        d = first_nonfinite(p.omega, i), q = kWatchAngularVelocity;
      if (d < 0)
        d = first_nonfinite(p.force, i), q = kWatchForce;
      if (d < 0)
        d = first_nonfinite(p.torque, i), q = kWatchTorque;
      if (d >= 0) {
        s.nonfinite = i;
        s.nonfinite_quantity = q;
        s.nonfinite_component = d;
        s.nonfinite_value = q == kWatchPosition          ? p.x(i, d)
                            : q == kWatchVelocity        ? p.v(i, d)
                            : q == kWatchAngularVelocity ? p.omega(i, d)
                            : q == kWatchForce           ? p.force(i, d)
                                                         : p.torque(i, d);
      }
    }
    const Vec3 xi = vec_cast<real>(load3(p.x, i)), vi = vec_cast<real>(load3(p.v, i)),
               wi = vec_cast<real>(load3(p.omega, i));
    const real ri = p.radius(i), mi = p.mass(i);
    const real speed2 = dot(vi, vi);
    const real speed = math::sqrt(speed2);
    if (speed > s.max_speed || (speed == s.max_speed && s.fastest >= 0 && i < s.fastest)) {
      s.max_speed = speed;
      s.fastest = i;
    }
    // A fixed particle's inverse inertia is 0 (it is at rest: no rotational energy).
    const real ii = p.inv_inertia(i);
    s.kinetic += real(0.5) * mi * speed2 + (ii > 0 ? real(0.5) / ii * dot(wi, wi) : real(0));
    // The unwrapped height: a wrap across a periodic face releases no potential energy.
    const Vec3 xu{unwrapped(p, box, i, 0), unwrapped(p, box, i, 1), unwrapped(p, box, i, 2)};
    s.potential -= mi * dot(gravity, xu);
    s.potential_scale +=
        mi * (abs(gravity.x * xu.x) + abs(gravity.y * xu.y) + abs(gravity.z * xu.z));
    real out = -1;
    const real lo3[3] = {lo.x, lo.y, lo.z}, hi3[3] = {hi.x, hi.y, hi.z}, x3[3] = {xi.x, xi.y, xi.z};
    for (int d = 0; d < 3; ++d) {
      if (box.along(d))
        continue; // between builds a particle may be up to skin/2 past a periodic face
      out = math::max(out, lo3[d] - x3[d]);
      out = math::max(out, x3[d] - hi3[d]);
    }
    if (out > 0 && (out > s.outside || (out == s.outside && i < s.outside_i))) {
      s.outside = out;
      s.outside_i = i;
    }
    const int mat_i = p.material(i);
    // Half list in CSR rows: each pair once, in the row of its lower index. Before the first
    // step (or after particles were removed) there is no list for these particles yet.
    const bool listed = static_cast<int>(nb.count.extent(0)) == p.n &&
                        static_cast<int>(nb.offset.extent(0)) == p.n + 1;
    const int first = listed ? nb.offset(i) : 0, end = listed ? first + nb.count(i) : 0;
    for (int k = first; k < end; ++k) {
      const int j = nb.neighbors(k);
      const Vec3 xj = vec_cast<real>(load3(p.x, j));
      const Vec3 d = (box.any() ? xj + vec_cast<real>(box.shift<S>(nb.image(k))) : xj) - xi;
      const real rj = p.radius(j), rsum = ri + rj;
      const real d2 = dot(d, d);
      if (!(d2 < rsum * rsum))
        continue;
      const real dist = math::sqrt(d2);
      const real delta = rsum - dist;
      const real r_eff = ri * rj / rsum;
      const PairParams& pp = pairs(mat_i * n_materials + p.material(j));
      // Hertz energy 2/5 F delta, Hooke 1/2 F delta (the undamped spring force F).
      s.elastic += energy_per_force() * spring(pp.e_star, r_eff, delta) * delta;
      const real frac = delta / math::min(ri, rj);
      const real approach = dist > 0 ? dot(vi - vec_cast<real>(load3(p.v, j)), d) / dist : real(0);
      note_overlap(s, frac, delta, approach, i, j);
    }
    for (int w = 0; w < walls.n; ++w) {
      const WallParams& wall = walls.w[w];
      const real dist = dot(xi - wall.point, wall.normal);
      if (!(dist < ri))
        continue;
      const real delta = ri - dist;
      const PairParams& pp = pairs(mat_i * n_materials + wall.material);
      const real f = spring(pp.e_star, ri, delta);
      s.elastic += energy_per_force() * f * delta;
      s.wall_force[w] += f;
      note_overlap(s, delta / ri, delta, -dot(vi - wall.velocity, wall.normal), i, -1 - w);
    }
  }

  KOKKOS_INLINE_FUNCTION void init(value_type& s) const { s = WatchScan(); }

  KOKKOS_INLINE_FUNCTION void join(value_type& a, const value_type& b) const { merge(a, b); }
  KOKKOS_INLINE_FUNCTION void join(volatile value_type& a, const volatile value_type& b) const {
    merge(a, b);
  }

private:
  template <class View>
  KOKKOS_INLINE_FUNCTION static int first_nonfinite(const View& v, int i) {
    for (int d = 0; d < 3; ++d)
      if (!finite(v(i, d)))
        return d;
    return -1;
  }
  KOKKOS_INLINE_FUNCTION static real abs(real a) { return a < 0 ? -a : a; }

  // Hertz normal force 4/3 E* sqrt(R*) delta^(3/2) (undamped); Hooke kn delta (e_star holds kn).
  KOKKOS_INLINE_FUNCTION real spring(real e_star, real r_eff, real delta) const {
    return hooke ? e_star * delta : real(4.0 / 3.0) * e_star * math::sqrt(r_eff * delta) * delta;
  }
  KOKKOS_INLINE_FUNCTION real energy_per_force() const { return hooke ? real(0.5) : real(0.4); }

  KOKKOS_INLINE_FUNCTION static void note_overlap(value_type& s, real frac, real delta,
                                                  real approach, int i, int j) {
    if (frac > s.overlap || (frac == s.overlap && s.overlap_i >= 0 && i < s.overlap_i)) {
      s.overlap = frac;
      s.overlap_depth = delta;
      s.overlap_speed = approach;
      s.overlap_i = i;
      s.overlap_j = j;
    }
  }

  // Ties go to the lower particle index, so every backend reports the same offender.
  template <class A, class B>
  KOKKOS_INLINE_FUNCTION static void merge(A& a, B& b) {
    if (b.nonfinite >= 0 && (a.nonfinite < 0 || b.nonfinite < a.nonfinite)) {
      a.nonfinite = b.nonfinite;
      a.nonfinite_quantity = b.nonfinite_quantity;
      a.nonfinite_component = b.nonfinite_component;
      a.nonfinite_value = b.nonfinite_value;
    }
    if (b.overlap_i >= 0 && (b.overlap > a.overlap || a.overlap_i < 0 ||
                             (b.overlap == a.overlap && b.overlap_i < a.overlap_i))) {
      a.overlap = b.overlap;
      a.overlap_depth = b.overlap_depth;
      a.overlap_speed = b.overlap_speed;
      a.overlap_i = b.overlap_i;
      a.overlap_j = b.overlap_j;
    }
    if (b.outside_i >= 0 && (a.outside_i < 0 || b.outside > a.outside ||
                             (b.outside == a.outside && b.outside_i < a.outside_i))) {
      a.outside = b.outside;
      a.outside_i = b.outside_i;
    }
    if (b.fastest >= 0 && (a.fastest < 0 || b.max_speed > a.max_speed ||
                           (b.max_speed == a.max_speed && b.fastest < a.fastest))) {
      a.max_speed = b.max_speed;
      a.fastest = b.fastest;
    }
    a.kinetic += b.kinetic;
    a.potential += b.potential;
    a.elastic += b.elastic;
    a.potential_scale += b.potential_scale;
    for (int w = 0; w < kMaxWalls; ++w)
      a.wall_force[w] += b.wall_force[w];
  }
};

} // namespace rolldem
