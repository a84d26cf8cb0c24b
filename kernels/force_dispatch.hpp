// A step's contact forces as two launches (pair_forces.hpp, then particle_forces.hpp), and the
// choice, once on the host, of the instantiation a scene's features need: no branch on
// friction, damping, rolling model, moving walls or recording is left in device code.
#pragma once
#include "pair_forces.hpp"
#include "particle_forces.hpp"

#include <string>

namespace rolldem {

template <class ExecSpace, bool F, bool D, RollingModels R, bool M, bool Rec>
void run_force_kernel(const ForceViews<ExecSpace>& v, ExecSpace space) {
  using Pairs = PairForceKernel<ExecSpace, F, D, R>;
  Kokkos::parallel_for("rolldem::pair_forces",
                       Kokkos::RangePolicy<ExecSpace>(space, 0, Pairs::work_items(v.n_slots)),
                       Pairs{v});
  Kokkos::parallel_for("rolldem::particle_forces", Kokkos::RangePolicy<ExecSpace>(space, 0, v.p.n),
                       ParticleForceKernel<ExecSpace, F, D, R, M, Rec>{v});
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
