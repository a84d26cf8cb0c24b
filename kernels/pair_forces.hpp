// The pair launch: the contact law of every slot of the half neighbour list, one slot per SIMD
// lane on CPUs (blocks of kLanes slots per work item, the lane loop vectorised) and one per
// thread on GPUs. Branch-free: a pair that is apart runs the same arithmetic with zero overlap
// and its results and histories are selected to zero. Writes SlotResults; nothing is scattered.
// Friction, damping and the rolling models are template parameters (force_dispatch.hpp).
#pragma once
#include "force_views.hpp"

// The lane loop's vectorisation request (host compilers; -fopenmp-simd or -fopenmp).
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define ROLLDEM_SIMD_LOOP
#else
#define ROLLDEM_SIMD_LOOP _Pragma("omp simd")
#endif

namespace rolldem {

template <class ExecSpace>
constexpr bool kHostLanes =
    Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible;

// A slot-indexed (capacity, 3) LayoutLeft View as three component arrays: in a lane loop over
// consecutive slots, plain pointers let the compiler see whole-vector loads and stores (through
// the View it emitted gathers and scatters).
struct SlotColumns {
  real *x, *y, *z;
  template <class View>
  static SlotColumns of(const View& v) {
    real* p = v.data();
    const size_t s = v.extent(0);
    return {p, p + s, p + 2 * s};
  }
  KOKKOS_FORCEINLINE_FUNCTION Vec3 load(int k) const { return {x[k], y[k], z[k]}; }
  KOKKOS_FORCEINLINE_FUNCTION void store(int k, Vec3 a) const {
    x[k] = a.x;
    y[k] = a.y;
    z[k] = a.z;
  }
};

template <class ExecSpace, bool Friction, bool Damping, RollingModels Rolling>
struct PairForceKernel {
  static constexpr bool kSpring = Rolling != 0; // CDT and EPSD keep a rolling spring
  // Slots per work item: a SIMD-friendly block on CPUs, one slot per thread on GPUs.
  static constexpr int kLanes = kHostLanes<ExecSpace> ? 64 : 1;
  ForceViews<ExecSpace> s;

  static int work_items(int slots) { return (slots + kLanes - 1) / kLanes; }

  // The memory a lane touches, as plain pointers, taken once per block.
  struct Lanes {
    const int *owner, *neighbor;
    const real* state; // PairStateView rows, pair_state::kWidth apart
    SlotColumns force, n_cross_ft, rolling, shear, spring;
    KOKKOS_FORCEINLINE_FUNCTION real get(int i, int field) const {
      return state[pair_state::kWidth * i + field];
    }
    KOKKOS_FORCEINLINE_FUNCTION Vec3 get3(int i, int field) const {
      const int at = pair_state::kWidth * i + field; // an index, not a pointer: gcc 12 vectorises
      return {state[at], state[at + 1], state[at + 2]}; // only this form into gathers
    }
  };

  KOKKOS_INLINE_FUNCTION void operator()(const int block) const {
    const int k0 = block * kLanes;
    slots(k0, k0 + kLanes < s.n_slots ? k0 + kLanes : s.n_slots);
  }

  // Slots k0 .. k1 - 1 as one lane loop (k1 - k0 <= kLanes keeps the loop's state in cache).
  KOKKOS_INLINE_FUNCTION void slots(const int k0, const int k1) const {
    const Lanes l{s.index.owner.data(),
                  s.nb.neighbors.data(),
                  s.state.data(),
                  SlotColumns::of(s.slot.force),
                  SlotColumns::of(s.slot.n_cross_ft),
                  SlotColumns::of(s.slot.rolling),
                  SlotColumns::of(s.nb.shear),
                  SlotColumns::of(s.nb.spring)};
    if (s.vector_lanes)
      lane_loop<true>(l, k0, k1);
    else
      lane_loop<false>(l, k0, k1);
  }

  // Vector: every slot through the branch-free law, SIMD lanes. Scalar: slots of pairs apart
  // skip the law (just their zeros are stored). Both give the same bits for every slot
  // (-ffp-contract=off); which is faster depends on the cache (Simulation picks, design.md).
  template <bool Vector>
  KOKKOS_FORCEINLINE_FUNCTION void lane_loop(const Lanes& l, const int k0, const int k1) const {
    if (s.one_pair >= 0) { // one pair type: its parameters stay in registers
      const PairParams pp = s.pairs(s.one_pair);
      if constexpr (Vector) {
        ROLLDEM_SIMD_LOOP
        for (int k = k0; k < k1; ++k)
          slot<false>(l, k, pp);
      } else {
        for (int k = k0; k < k1; ++k)
          slot<true>(l, k, pp);
      }
    } else {
      auto pp = [&](int k) {
        return s.pairs(s.p.material(l.owner[k]) * s.n_materials + s.p.material(l.neighbor[k]));
      };
      if constexpr (Vector) {
        ROLLDEM_SIMD_LOOP
        for (int k = k0; k < k1; ++k)
          slot<false>(l, k, pp(k));
      } else {
        for (int k = k0; k < k1; ++k)
          slot<true>(l, k, pp(k));
      }
    }
  }

  template <bool SkipApart>
  KOKKOS_FORCEINLINE_FUNCTION void slot(const Lanes& l, const int k, const PairParams& pp) const {
    const int i = l.owner[k], j = l.neighbor[k];
    using namespace pair_state;
    const Vec3 d = l.get3(j, kX) - l.get3(i, kX);
    const real ri = l.get(i, kRadius), rj = l.get(j, kRadius);
    const real rsum = ri + rj;
    const real d2 = dot(d, d);
    const bool touch = d2 < rsum * rsum;
    const Vec3 zero{0, 0, 0};
    if constexpr (SkipApart) {
      if (!touch) {
        l.force.store(k, zero);
        if constexpr (Friction) {
          l.shear.store(k, zero);
          l.n_cross_ft.store(k, zero);
        }
        if constexpr (kSpring) {
          l.spring.store(k, zero);
          l.rolling.store(k, zero);
        }
        return;
      }
    }
    const real dist = math::sqrt(d2);
    ContactKinematics c{};
    c.n = (1 / dist) * d;
    c.delta = touch ? rsum - dist : real(0);
    c.lever = ri;
    // R* = ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj), I* = 1 / (1/Ii + 1/Ij) from one division.
    const real inv_mi = l.get(i, kInvMass), inv_mj = l.get(j, kInvMass);
    const real inv_ii = l.get(i, kInvInertia), inv_ij = l.get(j, kInvInertia);
    {
      const real sm = inv_mi + inv_mj, si = inv_ii + inv_ij;
      const real q = 1 / (rsum * sm * si);
      c.r_eff = ri * rj * sm * si * q;
      c.m_eff = rsum * si * q;
      c.inertia_eff = rsum * sm * q;
    }
    c.inertia_roll = real(3.5) * c.inertia_eff; // I + m r^2 = 3.5 I for solid spheres
    const Vec3 wi = l.get3(i, kOmega), wj = l.get3(j, kOmega);
    c.dv = l.get3(i, kV) - l.get3(j, kV);
    c.w_lever = ri * wi + rj * wj;
    c.w_rel = wi - wj;
    if constexpr (Damping) {
      c.dv_pred = l.get3(i, kVDash) - l.get3(j, kVDash);
      c.w_lever_pred = ri * l.get3(i, kOmegaDash) + rj * l.get3(j, kOmegaDash);
    }
    Vec3 shear = Friction ? l.shear.load(k) : zero;
    Vec3 spring = kSpring ? l.spring.load(k) : zero;
    const ContactResult r = contact_force<Friction, Damping, Rolling>(pp, c, s.k, shear, spring);
    l.force.store(k, select(touch, r.force, zero));
    if constexpr (Friction) {
      l.shear.store(k, select(touch, shear, zero));
      l.n_cross_ft.store(k, select(touch, r.n_cross_ft, zero));
    }
    if constexpr (kSpring) {
      l.spring.store(k, select(touch, spring, zero));
      l.rolling.store(k, select(touch, r.rolling, zero));
    }
  }
};

} // namespace rolldem
