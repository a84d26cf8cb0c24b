// The pair launch: the contact law of every slot of the half neighbour list, one slot per SIMD
// lane on CPUs (blocks of kLanes slots per work item, the lane loop vectorised) and one per
// thread on GPUs. Branch-free: a pair that is apart runs the same arithmetic with zero overlap
// and its results and histories are selected to zero. Writes SlotResults; nothing is scattered.
// The law, friction, damping and rolling models are template parameters (force_dispatch.hpp).
#pragma once
#include "force_views.hpp"

#include <cstddef>
#include <type_traits>

// The lane loop's vectorisation request (host compilers; -fopenmp-simd or -fopenmp).
#if defined(__CUDA_ARCH__) || defined(__HIP_DEVICE_COMPILE__) || defined(__SYCL_DEVICE_ONLY__)
#define ROLLDEM_SIMD_LOOP
#else
#define ROLLDEM_SIMD_LOOP _Pragma("omp simd")
#if defined(__AVX512F__) && !defined(__CUDACC__) && !defined(__HIPCC__)
#include <immintrin.h>
#define ROLLDEM_AVX512_STAGING
#endif
#endif

namespace rolldem {

template <class ExecSpace>
constexpr bool kHostLanes =
    Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible;

// A slot-indexed (capacity, 3) LayoutLeft View as three component arrays: in a lane loop over
// consecutive slots, plain pointers let the compiler see whole-vector loads and stores (through
// the View it emitted gathers and scatters).
template <class T>
struct SlotColumns {
  T *x, *y, *z;
  template <class View>
  KOKKOS_INLINE_FUNCTION static SlotColumns of(const View& v) {
    T* p = v.data();
    const size_t s = v.extent(0);
    return {p, p + s, p + 2 * s};
  }
  KOKKOS_FORCEINLINE_FUNCTION Vec3T<T> load(int k) const { return {x[k], y[k], z[k]}; }
  KOKKOS_FORCEINLINE_FUNCTION void store(int k, Vec3T<T> a) const {
    x[k] = a.x;
    y[k] = a.y;
    z[k] = a.z;
  }
};

// P: the precision. The pair's geometry (separation, distance, overlap, normal) is computed in
// its state scalar S, where the overlap's cancellation r_i + r_j - |d| keeps its digits; the
// law and everything after it in the force scalar F.
// Law: HertzLaw or HookeLaw (contact_law.hpp), one per scene.
template <class ExecSpace, class P, bool Friction, bool Damping, RollingModels Rolling,
          class Law = HertzLaw>
struct PairForceKernel {
  using S = typename P::state;
  using F = typename P::force;
  using Vec3 = Vec3T<F>;
  static constexpr bool kSpring = Rolling != 0; // CDT and EPSD keep a rolling spring
  // Slots per work item: a SIMD-friendly block on CPUs, one slot per thread on GPUs.
  static constexpr int kLanes = kHostLanes<ExecSpace> ? 64 : 1;
  ForceViews<ExecSpace, P> s;

  static int work_items(int slots) { return (slots + kLanes - 1) / kLanes; }

  // The memory a lane touches, as plain pointers, taken once per block.
  struct Lanes {
    const int *owner, *neighbor;
    const S* state; // PairStateView rows, pair_state::kWidth apart
    SlotColumns<F> force, n_cross_ft, rolling, shear, spring;
  };

  // One body's record as the law reads it: field f at a[f * Stride]. Stride 1 is a row of the
  // packed state itself; Stride kLanes is a lane of a staged block (below).
  template <int Stride>
  struct Record {
    const S* a;
    KOKKOS_FORCEINLINE_FUNCTION S get(int f) const { return a[f * Stride]; }
    KOKKOS_FORCEINLINE_FUNCTION Vec3T<S> get3(int f) const {
      return {a[f * Stride], a[(f + 1) * Stride], a[(f + 2) * Stride]};
    }
    KOKKOS_FORCEINLINE_FUNCTION Vec3T<S> position() const { return get3(pair_state::kX); }
    // In the law's scalar.
    KOKKOS_FORCEINLINE_FUNCTION F getf(int f) const { return static_cast<F>(get(f)); }
    KOKKOS_FORCEINLINE_FUNCTION Vec3 get3f(int f) const { return vec_cast<F>(get3(f)); }
  };

  // A block's records transposed into lanes before the vector law runs: field f of lane q at
  // side[f * kLanes + q]. Gathering the 18 used fields of both bodies cost more than the law itself
  // (AVX-512 gathers: 62 % of the launch's samples); the copy is plain loads and stores, and
  // the law then reads whole vectors. The values are the same, so are the results' bits.
  static constexpr int kStagedFields = pair_state::kOmegaDash + 3;
  struct Staged {
    alignas(64) S i[kStagedFields * kLanes];
    alignas(64) S j[kStagedFields * kLanes];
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
                  SlotColumns<F>::of(s.slot.force),
                  SlotColumns<F>::of(s.slot.n_cross_ft),
                  SlotColumns<F>::of(s.slot.rolling),
                  SlotColumns<F>::of(s.nb.shear),
                  SlotColumns<F>::of(s.nb.spring)};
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
      const PairParamsT<F> pp = s.pairs(s.one_pair);
      const PairParamsT<F>* one = &pp; // by pointer: nvcc takes `return pp` for a local's address
      lane_loop<Vector>(l, k0, k1, [one](int) -> const PairParamsT<F>& { return *one; });
    } else {
      lane_loop<Vector>(l, k0, k1, [&](int k) -> const PairParamsT<F>& {
        return s.pairs(s.material(l.owner[k]) * s.n_materials + s.material(l.neighbor[k]));
      });
    }
  }

  template <bool Vector, class PairOf>
  KOKKOS_FORCEINLINE_FUNCTION void lane_loop(const Lanes& l, const int k0, const int k1,
                                             const PairOf& pair_of) const {
    if constexpr (Vector && kLanes > 1) {
      Staged st;
      stage(l, k0, k1, st);
      if (s.box.any()) // the partners across a periodic face, as images
        shift_images(k0, k1, st);
      ROLLDEM_SIMD_LOOP
      for (int k = k0; k < k1; ++k)
        slot<false>(l, k, Record<kLanes>{st.i + (k - k0)}, Record<kLanes>{st.j + (k - k0)},
                    pair_of(k));
    } else if (s.box.any()) { // scalar, or one slot per GPU thread (nothing to stage)
      for (int k = k0; k < k1; ++k)
        slot<!Vector>(
            l, k, Record<1>{row(l.state, l.owner[k])},
            ShiftedRecord{row(l.state, l.neighbor[k]), s.box.template shift<S>(s.nb.image(k))},
            pair_of(k));
    } else {
      for (int k = k0; k < k1; ++k)
        slot<!Vector>(l, k, Record<1>{row(l.state, l.owner[k])},
                      Record<1>{row(l.state, l.neighbor[k])}, pair_of(k));
    }
  }

  // A partner's row seen through its periodic image: the position shifted, the rest as is.
  struct ShiftedRecord : Record<1> {
    Vec3T<S> shift;
    KOKKOS_FORCEINLINE_FUNCTION ShiftedRecord(const S* row, Vec3T<S> sh)
        : Record<1>{row}, shift(sh) {}
    KOKKOS_FORCEINLINE_FUNCTION Vec3T<S> position() const {
      return Record<1>::get3(pair_state::kX) + shift;
    }
  };

  // Staged partners of slots k0 .. k1 - 1 moved to their images: x_j + shift, the same sum the
  // scalar path's ShiftedRecord makes (so both give the same bits).
  KOKKOS_FORCEINLINE_FUNCTION void shift_images(const int k0, const int k1, Staged& st) const {
    for (int k = k0; k < k1; ++k) {
      const Vec3T<S> sh = s.box.template shift<S>(s.nb.image(k));
      S* xj = st.j + (k - k0);
      xj[(pair_state::kX + 0) * kLanes] = xj[(pair_state::kX + 0) * kLanes] + sh.x;
      xj[(pair_state::kX + 1) * kLanes] = xj[(pair_state::kX + 1) * kLanes] + sh.y;
      xj[(pair_state::kX + 2) * kLanes] = xj[(pair_state::kX + 2) * kLanes] + sh.z;
    }
  }

  // Particle i's record (64-bit offsets: kWidth * i overflows int beyond 89 million particles).
  KOKKOS_FORCEINLINE_FUNCTION static const S* row(const S* state, const int i) {
    return state + static_cast<std::ptrdiff_t>(pair_state::kWidth) * i;
  }

  // Both bodies' records of slots k0 .. k1 - 1 into lanes: with AVX-512, eight records at a
  // time as three 8 x 8 transposes in registers; otherwise (and for the tail) copied one by one.
  KOKKOS_FORCEINLINE_FUNCTION static void stage(const Lanes& l, const int k0, const int k1,
                                                Staged& st) {
    int k = k0;
#if defined(ROLLDEM_AVX512_STAGING)
    if constexpr (kLanes % 8 == 0 && std::is_same_v<S, double>) // the transposes are of doubles
      for (; k + 8 <= k1; k += 8) {
        transpose_records(l.state, l.owner + k, st.i + (k - k0));
        transpose_records(l.state, l.neighbor + k, st.j + (k - k0));
      }
#endif
    for (; k < k1; ++k) {
      const S* a = row(l.state, l.owner[k]);
      const S* b = row(l.state, l.neighbor[k]);
      const int q = k - k0;
      for (int f = 0; f < kStagedFields; ++f) {
        st.i[f * kLanes + q] = a[f];
        st.j[f * kLanes + q] = b[f];
      }
    }
  }

#if defined(ROLLDEM_AVX512_STAGING)
#pragma GCC diagnostic push
// gcc 12's intrinsics start from _mm512_undefined_pd(), which it then reports (its bug 105593).
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"
  // Records of particles id[0..7] (three cache lines each) to out[f * kLanes + q] = field f of
  // record q: per line, unpack pairs, then swap 128-bit lanes twice (24 shuffles per line).
  static void transpose_records(const double* state, const int* id, double* out) {
    for (int line = 0; line * 8 < kStagedFields; ++line) {
      __m512d r[8];
      for (int q = 0; q < 8; ++q)
        r[q] = _mm512_loadu_pd(row(state, id[q]) + 8 * line);
      __m512d lo[4], hi[4];
      for (int m = 0; m < 4; ++m) {
        lo[m] = _mm512_unpacklo_pd(r[2 * m], r[2 * m + 1]); // fields 0 2 4 6 of two records
        hi[m] = _mm512_unpackhi_pd(r[2 * m], r[2 * m + 1]); // fields 1 3 5 7
      }
      __m512d out_field[8];
      for (int h = 0; h < 2; ++h) {
        const __m512d* t = h == 0 ? lo : hi;
        const __m512d x0 = _mm512_shuffle_f64x2(t[0], t[1], 0x88); // fields 0, 4: records 0-3
        const __m512d y0 = _mm512_shuffle_f64x2(t[0], t[1], 0xDD); // fields 2, 6
        const __m512d x1 = _mm512_shuffle_f64x2(t[2], t[3], 0x88); // records 4-7
        const __m512d y1 = _mm512_shuffle_f64x2(t[2], t[3], 0xDD);
        out_field[h + 0] = _mm512_shuffle_f64x2(x0, x1, 0x88);
        out_field[h + 4] = _mm512_shuffle_f64x2(x0, x1, 0xDD);
        out_field[h + 2] = _mm512_shuffle_f64x2(y0, y1, 0x88);
        out_field[h + 6] = _mm512_shuffle_f64x2(y0, y1, 0xDD);
      }
      for (int f = 0; f < 8 && 8 * line + f < kStagedFields; ++f)
        _mm512_store_pd(out + (8 * line + f) * kLanes, out_field[f]);
    }
  }
#pragma GCC diagnostic pop
#endif

  template <bool SkipApart, class Ri, class Rj>
  KOKKOS_FORCEINLINE_FUNCTION void slot(const Lanes& l, const int k, const Ri& bi, const Rj& bj,
                                        const PairParamsT<F>& pp) const {
    using namespace pair_state;
    const Vec3T<S> d = bj.position() - bi.position();
    const S ri_s = bi.get(kRadius), rj_s = bj.get(kRadius);
    const S rsum_s = ri_s + rj_s;
    const S d2 = dot(d, d);
    const bool touch = d2 < rsum_s * rsum_s;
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
    const S dist = math::sqrt(d2);
    ContactKinematicsT<F> c{};
    c.n = vec_cast<F>((1 / dist) * d);
    c.delta = static_cast<F>(touch ? rsum_s - dist : S(0));
    const F ri = static_cast<F>(ri_s), rj = static_cast<F>(rj_s), rsum = ri + rj;
    c.lever = ri;
    // R* = ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj), I* = 1 / (1/Ii + 1/Ij) from one division.
    const F inv_mi = bi.getf(kInvMass), inv_mj = bj.getf(kInvMass);
    const F inv_ii = bi.getf(kInvInertia), inv_ij = bj.getf(kInvInertia);
    {
      const F sm = inv_mi + inv_mj, si = inv_ii + inv_ij;
      const F q = 1 / (rsum * sm * si);
      c.r_eff = ri * rj * sm * si * q;
      c.m_eff = rsum * si * q;
      c.inertia_eff = rsum * sm * q;
    }
    c.inertia_roll = F(3.5) * c.inertia_eff; // I + m r^2 = 3.5 I for solid spheres
    const Vec3 wi = bi.get3f(kOmega), wj = bj.get3f(kOmega);
    c.dv = vec_cast<F>(bi.get3(kV) - bj.get3(kV));
    c.w_lever = ri * wi + rj * wj;
    c.w_rel = wi - wj;
    if constexpr (Damping) {
      c.dv_pred = vec_cast<F>(bi.get3(kVDash) - bj.get3(kVDash));
      c.w_lever_pred = ri * bi.get3f(kOmegaDash) + rj * bj.get3f(kOmegaDash);
    }
    Vec3 shear = Friction ? l.shear.load(k) : zero;
    Vec3 spring = kSpring ? l.spring.load(k) : zero;
    const ContactResultT<F> r =
        contact_force<Friction, Damping, Rolling, Law>(pp, c, s.k, shear, spring);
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
