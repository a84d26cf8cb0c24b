// Binned profiles along one axis (profiles.csv, docs/outputs.md): per bin the solid volume, the
// mass and momentum, the velocity fluctuations about the bin's mean and the Love-Weber contact
// sum. One launch, one team per bin: the team reduces over every particle (what of each sphere
// lies in the bin, by exact spherical-cap slicing), then, with the bin's mean velocity, over
// the particles again (fluctuations), then over every slot of the half list (the part of each
// contact's branch vector inside the bin). Nothing is scattered and no atomics are used; on CPUs
// a team is one thread, so each bin's sums run in one fixed order: Serial == OpenMP bit for bit,
// at any thread count. Only the bins come back to the host. The cost is bins x (particles +
// slots) per output row (output rows only, and only for scenes with [profiles]).
// Templated on the View types it reads, not on Simulation (as contact_count.hpp).
#pragma once
#include "periodic_box.hpp"
#include "types.hpp"

#include <Kokkos_Core.hpp>

#include <array>
#include <vector>

namespace rolldem {

//! N summed doubles: the value type of the team reductions.
template <int N>
struct ProfileSums {
  double s[N];
  KOKKOS_INLINE_FUNCTION ProfileSums() {
    for (int k = 0; k < N; ++k)
      s[k] = 0;
  }
  KOKKOS_INLINE_FUNCTION ProfileSums& operator+=(const ProfileSums& o) {
    for (int k = 0; k < N; ++k)
      s[k] += o.s[k];
    return *this;
  }
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile ProfileSums& o) volatile {
    for (int k = 0; k < N; ++k)
      s[k] += o.s[k];
  }
};

} // namespace rolldem

namespace Kokkos {
template <int N>
struct reduction_identity<rolldem::ProfileSums<N>> {
  KOKKOS_FORCEINLINE_FUNCTION static rolldem::ProfileSums<N> sum() {
    return rolldem::ProfileSums<N>();
  }
};
} // namespace Kokkos

namespace rolldem {

//! The bins: `bins` equal bins of [lo, hi] along `axis` (0, 1, 2), each of volume
//! (hi - lo) / bins * cross_section. Along a periodic axis of `box`, [lo, hi] lies within the box
//! and coordinates are taken wrapped into it (between list builds a particle may be up to half a
//! skin past a face), and what crosses a face counts on the other side.
struct ProfileBins {
  int axis = 2;
  int bins = 1;
  real lo = 0, hi = 1;
  real cross_section = 1; // m^2
  PeriodicBox box{};

  // Bin b's lower edge (b = bins: hi). One function for both sides of an edge, so the pieces of
  // a sphere or a branch vector add up to the whole.
  KOKKOS_INLINE_FUNCTION real edge(int b) const {
    return b >= bins ? hi : lo + (hi - lo) * static_cast<real>(b) / static_cast<real>(bins);
  }
  real volume(int b) const { return (edge(b + 1) - edge(b)) * cross_section; }
  KOKKOS_INLINE_FUNCTION bool periodic() const { return box.along(axis); }
  KOKKOS_INLINE_FUNCTION real length() const { return box.length[axis]; }
  // A coordinate along the axis, wrapped into the box along a periodic axis.
  KOKKOS_INLINE_FUNCTION real wrapped(real s) const {
    if (!periodic())
      return s;
    const real l0 = box.lo[axis], len = box.length[axis];
    if (s >= l0 + len)
      s -= len;
    else if (s < l0)
      s += len;
    return s;
  }
};

//! The fraction of a sphere's volume between the planes at t0 < t1 (in units of its radius,
//! from its centre; clipped to [-1, 1]): F(t1) - F(t0) with F(t) = (3t - t^3)/4, the integral of
//! the cross-section pi (1 - t^2) over the sphere's volume 4 pi / 3.
KOKKOS_INLINE_FUNCTION real sphere_fraction_between(real t0, real t1) {
  const auto F = [](real t) {
    t = t < -1 ? real(-1) : (t > 1 ? real(1) : t);
    return (3 * t - t * t * t) / 4;
  };
  return t1 > t0 ? F(t1) - F(t0) : real(0);
}

//! What of the sphere at axial coordinate c (wrapped), radius r, lies in [e0, e1): a fraction of
//! its volume (its images across a periodic axis included).
KOKKOS_INLINE_FUNCTION real sphere_in_bin(const ProfileBins& bins, real c, real r, real e0,
                                          real e1) {
  real w = 0;
  const int k0 = bins.periodic() ? -1 : 0, k1 = bins.periodic() ? 1 : 0;
  for (int k = k0; k <= k1; ++k) {
    const real ck = c + static_cast<real>(k) * bins.length();
    if (ck + r <= e0 || ck - r >= e1)
      continue;
    w += sphere_fraction_between((e0 - ck) / r, (e1 - ck) / r);
  }
  return w;
}

//! The fraction of the branch vector from axial coordinate a (wrapped) to a + la that lies in
//! bin [e0, e1) (its images included); a branch vector normal to the axis (la = 0) counts wholly
//! in the bin holding it (the last bin holds hi as well).
KOKKOS_INLINE_FUNCTION real segment_in_bin(const ProfileBins& bins, real a, real la, real e0,
                                           real e1, bool last) {
  const real u0 = la < 0 ? a + la : a, u1 = la < 0 ? a : a + la, len = u1 - u0;
  real w = 0;
  const int k0 = bins.periodic() ? -1 : 0, k1 = bins.periodic() ? 1 : 0;
  for (int k = k0; k <= k1; ++k) {
    const real sk = static_cast<real>(k) * bins.length();
    const real v0 = u0 + sk, v1 = u1 + sk;
    if (len > 0) {
      const real lo = v0 > e0 ? v0 : e0, hi = v1 < e1 ? v1 : e1;
      if (hi > lo)
        w += (hi - lo) / len;
    } else if (v0 >= e0 && (v0 < e1 || (last && v0 == e1))) {
      w += 1;
    }
  }
  return w;
}

//! out += body(k, out) for k < count over the team: on CPUs, where a team is one thread, a plain
//! loop in index order; on GPUs the team's reduction.
template <bool Host, class Member, class Body, class T>
KOKKOS_INLINE_FUNCTION void team_sum(const Member& team, int count, const Body& body, T& out) {
  if constexpr (Host) {
    (void)team;
    for (int k = 0; k < count; ++k)
      body(k, out);
  } else {
    Kokkos::parallel_reduce(Kokkos::TeamThreadRange(team, count), body, out);
  }
}

//! The raw sums of one bin, as the launch returns them.
struct ProfileBinSums {
  double solid_volume = 0; // m^3 of sphere inside the bin
  double mass = 0;         // kg: each sphere's mass times its volume fraction inside
  double momentum[3] = {0, 0, 0};
  double kinetic[6] = {0, 0, 0, 0, 0, 0}; // sum w m v'_a v'_b: xx yy zz xy xz yz (v' = v - <v>)
  double contact[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}; // sum frac f_a l_b: xx yy zz xy xz yz yx zx zy
};

// The (a, b) indices of stored tensor component q (xx yy zz xy xz yz yx zx zy).
KOKKOS_INLINE_FUNCTION int tensor_a(int q) {
  constexpr int a[9] = {0, 1, 2, 0, 0, 1, 1, 2, 2};
  return a[q];
}
KOKKOS_INLINE_FUNCTION int tensor_b(int q) {
  constexpr int b[9] = {0, 1, 2, 1, 2, 2, 0, 0, 1};
  return b[q];
}

//! The sums of every bin. x, v, mass, radius: the n particles (positions as the list saw them,
//! wrapped at its last build); owner, neighbors, image (empty when no axis is periodic): the
//! list's first n_slots slots; force: each slot's contact force on its owner i (SlotResults),
//! its partner j at x_j + box.shift(image) seen from i. The contact's branch vector
//! l = x_j + shift - x_i; the sum is of f_ji (x) l, f_ji = -force the force on j.
template <class XView, class VView, class ScalarView, class IndexView, class ImageView,
          class ForceView>
std::vector<ProfileBinSums>
profile_sums(const ProfileBins& bins, const XView& x, const VView& v, const ScalarView& mass,
             const ScalarView& radius, int n, const IndexView& owner, const IndexView& neighbors,
             const ImageView& image, const ForceView& force, int n_slots) {
  using exec = typename XView::execution_space;
  using policy = Kokkos::TeamPolicy<exec>;
  using member = typename policy::member_type;
  constexpr int kSums = 1 + 1 + 3 + 6 + 9;
  Kokkos::View<double**, Kokkos::LayoutRight, typename XView::memory_space> out("profile_sums",
                                                                                bins.bins, kSums);
  const ProfileBins pb = bins;
  const int a = bins.axis;
  const bool periodic_list = bins.box.any();
  constexpr bool host =
      Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename XView::memory_space>::accessible;
  const policy teams = host ? policy(bins.bins, 1) : policy(bins.bins, Kokkos::AUTO);
  // Each slot once: where its branch vector starts along the axis and its length there (a pair
  // apart: a point far beyond every bin), and its nine products f_ji,a l_b; the teams then stream
  // these instead of gathering both particles' positions for every bin.
  using mem = typename XView::memory_space;
  Kokkos::View<real* [2], Kokkos::LayoutRight, mem> seg(
      Kokkos::view_alloc("profile_segments", Kokkos::WithoutInitializing), n_slots);
  Kokkos::View<real* [9], Kokkos::LayoutRight, mem> prod(
      Kokkos::view_alloc("profile_products", Kokkos::WithoutInitializing), n_slots);
  Kokkos::parallel_for(
      "rolldem::profile_slots", Kokkos::RangePolicy<exec>(0, n_slots), KOKKOS_LAMBDA(const int s) {
        const real f[3] = {-static_cast<real>(force(s, 0)), -static_cast<real>(force(s, 1)),
                           -static_cast<real>(force(s, 2))};
        if (f[0] == 0 && f[1] == 0 && f[2] == 0) { // apart
          seg(s, 0) = real(1e300);                 // a point beyond every bin: in none
          seg(s, 1) = 0;
          return;
        }
        const int i = owner(s), j = neighbors(s);
        const Vec3 sh = periodic_list ? pb.box.shift<real>(image(s)) : Vec3{0, 0, 0};
        const real l[3] = {(static_cast<real>(x(j, 0)) + sh.x) - static_cast<real>(x(i, 0)),
                           (static_cast<real>(x(j, 1)) + sh.y) - static_cast<real>(x(i, 1)),
                           (static_cast<real>(x(j, 2)) + sh.z) - static_cast<real>(x(i, 2))};
        seg(s, 0) = pb.wrapped(x(i, a));
        seg(s, 1) = l[a];
        for (int q = 0; q < 9; ++q)
          prod(s, q) = f[tensor_a(q)] * l[tensor_b(q)];
      });
  Kokkos::parallel_for(
      "rolldem::profiles", teams, KOKKOS_LAMBDA(const member& team) {
        const int b = team.league_rank();
        const real e0 = pb.edge(b), e1 = pb.edge(b + 1);
        const bool last = b == pb.bins - 1;
        // Volume, mass and momentum.
        ProfileSums<5> m;
        team_sum<host>(
            team, n,
            [&](const int i, ProfileSums<5>& acc) {
              const real r = radius(i);
              const real w = sphere_in_bin(pb, pb.wrapped(x(i, a)), r, e0, e1);
              if (w == 0)
                return;
              const real wm = w * mass(i);
              acc.s[0] += w * (real(4) / 3 * real(3.14159265358979323846) * r * r * r);
              acc.s[1] += wm;
              for (int d = 0; d < 3; ++d)
                acc.s[2 + d] += wm * v(i, d);
            },
            m);
        real u[3] = {0, 0, 0};
        for (int d = 0; d < 3; ++d)
          u[d] = m.s[1] > 0 ? m.s[2 + d] / m.s[1] : real(0);
        // Fluctuations about the bin's mean velocity.
        ProfileSums<6> k;
        team_sum<host>(
            team, n,
            [&](const int i, ProfileSums<6>& acc) {
              const real w = sphere_in_bin(pb, pb.wrapped(x(i, a)), radius(i), e0, e1);
              if (w == 0)
                return;
              const real wm = w * mass(i);
              const real dv[3] = {v(i, 0) - u[0], v(i, 1) - u[1], v(i, 2) - u[2]};
              for (int c = 0; c < 6; ++c)
                acc.s[c] += wm * dv[tensor_a(c)] * dv[tensor_b(c)];
            },
            k);
        // Contacts: the part of each branch vector inside the bin.
        ProfileSums<9> c;
        team_sum<host>(
            team, n_slots,
            [&](const int s, ProfileSums<9>& acc) {
              const real w = segment_in_bin(pb, seg(s, 0), seg(s, 1), e0, e1, last);
              if (w == 0)
                return;
              for (int q = 0; q < 9; ++q)
                acc.s[q] += w * prod(s, q);
            },
            c);
        Kokkos::single(Kokkos::PerTeam(team), [&]() {
          for (int q = 0; q < 5; ++q)
            out(b, q) = m.s[q];
          for (int q = 0; q < 6; ++q)
            out(b, 5 + q) = k.s[q];
          for (int q = 0; q < 9; ++q)
            out(b, 11 + q) = c.s[q];
        });
      });
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  std::vector<ProfileBinSums> sums(bins.bins);
  for (int b = 0; b < bins.bins; ++b) {
    ProfileBinSums& s = sums[b];
    s.solid_volume = h(b, 0);
    s.mass = h(b, 1);
    for (int d = 0; d < 3; ++d)
      s.momentum[d] = h(b, 2 + d);
    for (int q = 0; q < 6; ++q)
      s.kinetic[q] = h(b, 5 + q);
    for (int q = 0; q < 9; ++q)
      s.contact[q] = h(b, 11 + q);
  }
  return sums;
}

//! The particles' extent along `axis`: the lowest and highest point of any sphere, min(x - r)
//! and max(x + r) (the default range of the bins without a domain box).
template <class XView, class ScalarView>
std::array<real, 2> particle_extent(const XView& x, const ScalarView& radius, int n, int axis) {
  using exec = typename XView::execution_space;
  using reducer = Kokkos::MinMax<real>;
  typename reducer::value_type e;
  e.min_val = 0;
  e.max_val = 0;
  Kokkos::parallel_reduce(
      "rolldem::profile_extent", Kokkos::RangePolicy<exec>(0, n),
      KOKKOS_LAMBDA(const int i, typename reducer::value_type& m) {
        const real c = x(i, axis), r = radius(i);
        m.min_val = c - r < m.min_val ? c - r : m.min_val;
        m.max_val = c + r > m.max_val ? c + r : m.max_val;
      },
      reducer(e));
  return {e.min_val, e.max_val};
}

//! One bin's row of profiles.csv, from its sums (docs/outputs.md). Stresses are compression
//! positive (the pressure-tensor sign: a pile's vertical stress is > 0).
struct ProfileRow {
  double lo = 0, hi = 0;
  double solid_fraction = 0; // solid volume / bin volume
  double density = 0;        // kg/m^3: mass / bin volume
  double velocity[3] = {0, 0, 0};
  double temperature = 0; // m^2/s^2: sum w m |v'|^2 / (3 sum w m)
  double contact[9] = {}; // Pa: sum frac f_ji (x) l / V_bin (xx yy zz xy xz yz yx zx zy)
  double kinetic[6] = {}; // Pa: sum w m v' (x) v' / V_bin (xx yy zz xy xz yz)
};

inline ProfileRow profile_row(const ProfileBins& bins, int b, const ProfileBinSums& s) {
  ProfileRow r;
  r.lo = bins.edge(b);
  r.hi = bins.edge(b + 1);
  const double vol = bins.volume(b);
  r.solid_fraction = s.solid_volume / vol;
  r.density = s.mass / vol;
  for (int d = 0; d < 3; ++d)
    r.velocity[d] = s.mass > 0 ? s.momentum[d] / s.mass : 0.0;
  r.temperature = s.mass > 0 ? (s.kinetic[0] + s.kinetic[1] + s.kinetic[2]) / (3 * s.mass) : 0.0;
  for (int q = 0; q < 9; ++q)
    r.contact[q] = s.contact[q] / vol;
  for (int q = 0; q < 6; ++q)
    r.kinetic[q] = s.kinetic[q] / vol;
  return r;
}

} // namespace rolldem
