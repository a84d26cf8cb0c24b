// Picks, once on the host, the ForceKernel instantiation a scene's features need: no branch
// on friction, damping, rolling model, moving walls or recording is left in device code.
#pragma once
#include "force_kernel.hpp"
#include "slab_coloring.hpp"

#include <string>

namespace rolldem {

// CPUs (host-readable memory): three coloured launches over slabs, plain adds, a fixed order.
// Elsewhere (GPUs): one launch over particles with atomic adds.
template <class ExecSpace>
constexpr bool kColoredScatter =
    Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible;

template <class ExecSpace, bool F, bool D, RollingModels R, bool M, bool Rec,
          bool Atomic = !kColoredScatter<ExecSpace>>
void run_force_kernel(const ForceViews<ExecSpace>& v, ExecSpace space) {
  using Kernel = ForceKernel<ExecSpace, F, D, R, M, Rec, Atomic>;
  if constexpr (Atomic) {
    Kokkos::parallel_for(
        "rolldem::contact_forces",
        Kokkos::RangePolicy<ExecSpace, typename Kernel::PerParticle>(space, 0, v.p.n), Kernel{v});
  } else {
    Kernel k{v};
    for (int c = 0; c < SlabColoring<ExecSpace>::kColors; ++c) {
      k.s.first_slab = c;
      const int slabs = c < v.n_slabs ? (v.n_slabs - c + 2) / 3 : 0;
      Kokkos::parallel_for("rolldem::contact_forces",
                           Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>,
                                               typename Kernel::PerSlab>(space, 0, slabs),
                           k);
    }
  }
}

template <class ExecSpace>
using ForceFnPtr = void (*)(const ForceViews<ExecSpace>&, ExecSpace);

namespace detail {
template <class E, bool F, bool D, RollingModels R, bool M>
ForceFnPtr<E> pick_record(bool rec) {
  return rec ? &run_force_kernel<E, F, D, R, M, true> : &run_force_kernel<E, F, D, R, M, false>;
}
template <class E, bool F, bool D, RollingModels R>
ForceFnPtr<E> pick_moving(bool moving, bool rec) {
  return moving ? pick_record<E, F, D, R, true>(rec) : pick_record<E, F, D, R, false>(rec);
}
template <class E, bool F, bool D>
ForceFnPtr<E> pick_rolling(RollingModels models, bool moving, bool rec) {
  switch (models) {
  case kCdtBit:
    return pick_moving<E, F, D, kCdtBit>(moving, rec);
  case kEpsdBit:
    return pick_moving<E, F, D, kEpsdBit>(moving, rec);
  case kCdtAndEpsd:
    return pick_moving<E, F, D, kCdtAndEpsd>(moving, rec);
  default:
    return pick_moving<E, F, D, kNoRolling>(moving, rec);
  }
}
template <class E, bool F>
ForceFnPtr<E> pick_damping(bool damping, RollingModels policy, bool moving, bool rec) {
  return damping ? pick_rolling<E, F, true>(policy, moving, rec)
                 : pick_rolling<E, F, false>(policy, moving, rec);
}
} // namespace detail

template <class ExecSpace>
ForceFnPtr<ExecSpace> pick_force_kernel(const SceneFeatures& f, bool record) {
  const RollingModels policy = f.rolling();
  return f.friction
             ? detail::pick_damping<ExecSpace, true>(f.damping, policy, f.moving_walls, record)
             : detail::pick_damping<ExecSpace, false>(f.damping, policy, f.moving_walls, record);
}

// Human-readable name of the instantiation, printed by runs and benchmarks.
inline std::string force_kernel_name(const SceneFeatures& f) {
  const RollingModels r = f.rolling();
  const char* rolling = r == kCdtAndEpsd ? "mixed"
                        : r == kCdtBit   ? "cdt"
                        : r == kEpsdBit  ? "epsd"
                                         : "none";
  return std::string("contact<friction=") + (f.friction ? "on" : "off") +
         ",damping=" + (f.damping ? "on" : "off") + ",rolling=" + rolling +
         ",walls=" + (f.moving_walls ? "moving" : "fixed") + ">";
}

} // namespace rolldem
