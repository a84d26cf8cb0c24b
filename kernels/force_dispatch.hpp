// A step's contact forces as two launches (pair_forces.hpp, then particle_forces.hpp), and the
// choice, once on the host, of the instantiation a scene's features need: no branch on
// the contact law, friction, damping, rolling model, moving walls or recording is left in device
// code.
#pragma once
#include "pair_forces.hpp"
#include "particle_forces.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#if defined(__GNUC__)
#define ROLLDEM_NOINLINE __attribute__((noinline))
#else
#define ROLLDEM_NOINLINE
#endif

namespace rolldem {

// CPUs: the two launches fused and cache-blocked. Each thread takes one stripe of particles
// (rows) and walks it in chunks: the pair lanes of a chunk's rows, then the sums of the chunk's
// particles, while the chunk's slot results are still in cache. A particle's column holds
// slots of lower rows only, so it is complete once its chunk is done, unless a slot comes from
// the previous stripe (another thread): those few particles are summed in a second, short
// launch. The sums themselves are the same, in the same order, as the two-launch form.
// The same schedule makes the particle launch's in-place prediction safe: particle i's row is
// read only by the slots of rows up to i that reach it (half list: a row holds higher indices
// only), and those have all run when i is summed, in its own stripe or, for a deferred particle,
// in the first launch.
template <class ExecSpace, class P, bool F, bool D, RollingModels R, bool M, bool Rec,
          class Law = HertzLaw>
struct BlockedForceKernel {
  static constexpr int kChunk = 256; // particles per chunk: ~1000 slots, their results in L2
  using Pairs = PairForceKernel<ExecSpace, P, F, D, R, Law>;
  using Particles = ParticleForceKernel<ExecSpace, P, F, D, R, M, Rec, Law>;
  Pairs pairs;
  Particles particles;
  int n, stripes;

  struct Stripes {};
  struct Deferred {};
  KOKKOS_INLINE_FUNCTION int stripe_begin(int t) const {
    return ContactIndex<ExecSpace>::stripe_begin(n, stripes, t);
  }
  KOKKOS_INLINE_FUNCTION int first_row_reaching(int i) const {
    return pairs.s.index.first_row_reaching(i);
  }
  // moved2: the largest |x(t+2dt) - x_build|^2 of the particles summed (Max reduction).
  KOKKOS_INLINE_FUNCTION void operator()(Stripes, const int t, real& moved2) const {
    const int a = stripe_begin(t), b = stripe_begin(t + 1);
    const auto& offset = pairs.s.nb.offset;
    for (int c0 = a; c0 < b; c0 += kChunk) {
      const int c1 = c0 + kChunk < b ? c0 + kChunk : b;
      for (int k = offset(c0), end = offset(c1); k < end; k += Pairs::kLanes)
        pairs.slots(k, k + Pairs::kLanes < end ? k + Pairs::kLanes : end);
      const real m = sum_chunk(c0, c1, a);
      moved2 = m > moved2 ? m : moved2;
    }
  }
  // A function of its own: inlined into the stripe loop beside the pair lanes, gcc spilled
  // even the sums' registers to the stack (no measurable time, but clean loops).
  KOKKOS_FUNCTION ROLLDEM_NOINLINE real sum_chunk(const int c0, const int c1, const int a) const {
    real moved2 = 0;
    for (int i = c0; i < c1; ++i)
      if (first_row_reaching(i) >= a) {
        const real d2 = particles.particle(i);
        moved2 = d2 > moved2 ? d2 : moved2;
      }
    return moved2;
  }
  // The k-th particle of the contact index's deferred list (made for these stripes).
  KOKKOS_INLINE_FUNCTION void operator()(Deferred, const int k, real& moved2) const {
    const real d2 = particles.particle(pairs.s.index.deferred(k));
    moved2 = d2 > moved2 ? d2 : moved2;
  }
};

// Returns the largest |x(t+2dt) - x_build|^2 of the next step's opening (v.predict), else 0.
template <class ExecSpace, class P, bool F, bool D, RollingModels R, bool M, bool Rec,
          class Law = HertzLaw>
real run_force_kernel(const ForceViews<ExecSpace, P>& v, ExecSpace space) {
  using Pairs = PairForceKernel<ExecSpace, P, F, D, R, Law>;
  using Particles = ParticleForceKernel<ExecSpace, P, F, D, R, M, Rec, Law>;
  real moved2 = 0, deferred2 = 0;
  if constexpr (kHostLanes<ExecSpace>) {
    using Blocked = BlockedForceKernel<ExecSpace, P, F, D, R, M, Rec, Law>;
    // A sub-domain's ghost rows: their slots reach owned particles from rows above every owned
    // one, so they are evaluated before the stripes sum anything.
    if (v.ghost_slots < v.n_slots) {
      const Pairs pairs{v};
      const int first = v.ghost_slots, end = v.n_slots, slots = end - first;
      Kokkos::parallel_for(
          "rolldem::ghost_pair_forces",
          Kokkos::RangePolicy<ExecSpace>(space, 0, Pairs::work_items(slots)),
          KOKKOS_LAMBDA(const int block) {
            const int k0 = first + block * Pairs::kLanes;
            pairs.slots(k0, k0 + Pairs::kLanes < end ? k0 + Pairs::kLanes : end);
          });
    }
    const int stripes = ContactIndex<ExecSpace>::stripes_for(v.p.n, space);
    const Blocked k{Pairs{v}, Particles{v}, v.p.n, stripes};
    Kokkos::parallel_reduce(
        "rolldem::contact_forces",
        Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Static>, typename Blocked::Stripes>(
            space, 0, stripes),
        k, Kokkos::Max<real>(moved2));
    if (stripes > 1) {
      if (v.index.stripes != stripes) // the list was made for another thread count
        throw std::logic_error("contact_forces: the contact index's deferred list is for " +
                               std::to_string(v.index.stripes) + " stripes, not " +
                               std::to_string(stripes));
      Kokkos::parallel_reduce(
          "rolldem::contact_forces_deferred",
          Kokkos::RangePolicy<ExecSpace, typename Blocked::Deferred>(space, 0, v.index.n_deferred),
          k, Kokkos::Max<real>(deferred2));
    }
  } else {
    Kokkos::parallel_for("rolldem::pair_forces",
                         Kokkos::RangePolicy<ExecSpace>(space, 0, Pairs::work_items(v.n_slots)),
                         Pairs{v});
    const Particles k{v};
    Kokkos::parallel_reduce(
        "rolldem::particle_forces", Kokkos::RangePolicy<ExecSpace>(space, 0, v.p.n),
        KOKKOS_LAMBDA(const int i, real& m) {
          const real d2 = k.particle(i);
          m = d2 > m ? d2 : m;
        },
        Kokkos::Max<real>(moved2));
  }
  return moved2 > deferred2 ? moved2 : deferred2;
}

template <class ExecSpace, class P = DoublePrecision>
using ForceFnPtr = real (*)(const ForceViews<ExecSpace, P>&, ExecSpace);

namespace detail {
template <class E, class P, class L, bool F, bool D, RollingModels R, bool M>
ForceFnPtr<E, P> pick_record(bool rec) {
  return rec ? &run_force_kernel<E, P, F, D, R, M, true, L>
             : &run_force_kernel<E, P, F, D, R, M, false, L>;
}
template <class E, class P, class L, bool F, bool D, RollingModels R>
ForceFnPtr<E, P> pick_moving(bool moving, bool rec) {
  return moving ? pick_record<E, P, L, F, D, R, true>(rec)
                : pick_record<E, P, L, F, D, R, false>(rec);
}
template <class E, class P, class L, bool F, bool D>
ForceFnPtr<E, P> pick_rolling(RollingModels models, bool moving, bool rec) {
  switch (models) {
  case kCdtBit:
    return pick_moving<E, P, L, F, D, kCdtBit>(moving, rec);
  case kEpsdBit:
    return pick_moving<E, P, L, F, D, kEpsdBit>(moving, rec);
  case kCdtAndEpsd:
    return pick_moving<E, P, L, F, D, kCdtAndEpsd>(moving, rec);
  default:
    return pick_moving<E, P, L, F, D, kNoRolling>(moving, rec);
  }
}
template <class E, class P, class L, bool F>
ForceFnPtr<E, P> pick_damping(bool damping, RollingModels policy, bool moving, bool rec) {
  return damping ? pick_rolling<E, P, L, F, true>(policy, moving, rec)
                 : pick_rolling<E, P, L, F, false>(policy, moving, rec);
}
} // namespace detail

//! One law's 32 instantiations (friction x damping x rolling x moving walls x record).
template <class ExecSpace, class P, class Law>
ForceFnPtr<ExecSpace, P> pick_law_force_kernel(const SceneFeatures& f, bool record) {
  const RollingModels policy = f.rolling();
  return f.friction ? detail::pick_damping<ExecSpace, P, Law, true>(f.damping, policy,
                                                                    f.moving_walls, record)
                    : detail::pick_damping<ExecSpace, P, Law, false>(f.damping, policy,
                                                                     f.moving_walls, record);
}

//! The Hooke law's instantiations: declared here, defined and explicitly instantiated in their
//! own translation units (simulation_<backend>_<precision>_hooke.cpp, generated from
//! hooke_instance.cpp.in), so the Hertz ones and they compile in parallel and no unit grows.
template <class ExecSpace, class P>
ForceFnPtr<ExecSpace, P> pick_hooke_force_kernel(const SceneFeatures& f, bool record);

template <class ExecSpace, class P = DoublePrecision>
ForceFnPtr<ExecSpace, P> pick_force_kernel(const SceneFeatures& f, bool record) {
  return f.law == ContactLawKind::Hooke ? pick_hooke_force_kernel<ExecSpace, P>(f, record)
                                        : pick_law_force_kernel<ExecSpace, P, HertzLaw>(f, record);
}

// Human-readable name of the instantiation, printed by runs and benchmarks.
inline std::string force_kernel_name(const SceneFeatures& f,
                                     Precision precision = Precision::Double) {
  const RollingModels r = f.rolling();
  const char* rolling = r == kCdtAndEpsd ? "mixed"
                        : r == kCdtBit   ? "cdt"
                        : r == kEpsdBit  ? "epsd"
                                         : "none";
  return std::string("contact<") + (f.law == ContactLawKind::Hooke ? "law=hooke," : "") +
         "friction=" + (f.friction ? "on" : "off") + ",damping=" + (f.damping ? "on" : "off") +
         ",rolling=" + rolling + ",walls=" + (f.moving_walls ? "moving" : "fixed") +
         (precision == Precision::Double ? ""
                                         : std::string(",precision=") + precision_name(precision)) +
         ">";
}

} // namespace rolldem
