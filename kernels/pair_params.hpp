//! The contact parameters the kernels read, per material pair, and the rolling-model enum the
//! whole code uses. Pure: depends on nothing but kernels/types.hpp (no scene, no std::string), so
//! every device translation unit can include it; setup/mixing_rules.hpp builds it from a scene.
#pragma once
#include "contact_law_kind.hpp"
#include "rolling_model.hpp"
#include "types.hpp"

namespace rolldem {

//! The set of rolling models one force-kernel instantiation contains, as bits of RollingModel:
//! 0 (none), kCdtBit, kEpsdBit, or both (then the model is read per pair).
using RollingModels = unsigned;
KOKKOS_INLINE_FUNCTION constexpr RollingModels rolling_bit(RollingModel m) {
  return m == RollingModel::None ? 0u : 1u << static_cast<int>(m);
}
constexpr RollingModels kNoRolling = 0;
constexpr RollingModels kCdtBit = rolling_bit(RollingModel::Cdt);
constexpr RollingModels kEpsdBit = rolling_bit(RollingModel::Epsd);
constexpr RollingModels kCdtAndEpsd = kCdtBit | kEpsdBit;

//! One material pair (index material_i * n_materials + material_j); symmetric. In T, the
//! contact law's scalar (PairParams: double, as the contact table builds it; the force
//! kernels read a PairParamsT<force> copy, so a float law never promotes to double).
//! The first four fields are the law's (the table's `law` says which): they keep the struct at
//! 64 bytes for either law. Hertz (the names): E*, G*, gamma_n, sqrt(S_t/S_n). Hooke (LAMMPS
//! gran/hooke/history, per unit effective mass): kn [N/m], kt [N/m], gamma_n [1/s], gamma_t
//! [1/s], read through the accessors below.
template <class T>
struct PairParamsT {
  T e_star = 0;          //!< Hertz: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2. Hooke: kn
  T g_star = 0;          //!< Hertz: 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2. Hooke: kt
  T gamma_n = 0;         //!< Hertz: dimensionless damping giving the pair's restitution
                         //!< (restitution.hpp). Hooke: gamma_n [1/s], F = -m* gamma_n v_n
  T sqrt_st_over_sn = 0; //!< Hertz: sqrt(S_t / S_n) = sqrt(4 G* / E*), for the tangential
                         //!< damping. Hooke: gamma_t [1/s], F = -m* gamma_t v_t
  T mu = 0;              //!< sliding friction coefficient tan(phi)
  T mu_r = 0;            //!< rolling resistance coefficient tan(psi)
  T rolling_damping = 0; //!< eta_r, fraction of critical rolling damping
  RollingModel rolling = RollingModel::None;
  //! Hooke: 1 = limit_damping, F_n >= 0 (rolldem's default); 0 = LAMMPS's default, the
  //! dashpot may pull as the pair separates. Hertz: unused (its force is never below 0).
  //! An int in the struct's padding: 64 bytes in double.
  int limit_damping = 1;

  KOKKOS_INLINE_FUNCTION T kn() const { return e_star; }
  KOKKOS_INLINE_FUNCTION T kt() const { return g_star; }
  KOKKOS_INLINE_FUNCTION T hooke_gamma_n() const { return gamma_n; }
  KOKKOS_INLINE_FUNCTION T hooke_gamma_t() const { return sqrt_st_over_sn; }

  template <class U>
  PairParamsT<U> as() const {
    return {static_cast<U>(e_star),
            static_cast<U>(g_star),
            static_cast<U>(gamma_n),
            static_cast<U>(sqrt_st_over_sn),
            static_cast<U>(mu),
            static_cast<U>(mu_r),
            static_cast<U>(rolling_damping),
            rolling,
            limit_damping};
  }
};
using PairParams = PairParamsT<real>;

//! Which code paths a scene needs; each picks a kernel instantiation (force_dispatch.hpp).
struct SceneFeatures {
  bool friction = false; //!< some pair has mu > 0
  bool damping = false;  //!< some pair has restitution < 1
  bool cdt = false;      //!< some pair uses CDT with mu_r > 0
  bool epsd = false;     //!< some pair uses EPSD with mu_r > 0
  bool moving_walls = false;
  ContactLawKind law = ContactLawKind::Hertz; //!< the scene's law (one per scene: a kernel family)
  RollingModels rolling() const { return (cdt ? kCdtBit : 0u) | (epsd ? kEpsdBit : 0u); }
};
// Checkpoints store SceneFeatures as its bytes: no padding may hold uninitialised bytes.
static_assert(sizeof(SceneFeatures) == 6, "SceneFeatures: keep it free of padding");

} // namespace rolldem
