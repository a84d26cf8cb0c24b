//! The contact parameters the kernels read, per material pair, and the rolling-model enum the
//! whole code uses. Pure: depends on nothing but kernels/types.hpp (no scene, no std::string), so
//! every device translation unit can include it; setup/mixing_rules.hpp builds it from a scene.
#pragma once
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

//! One material pair (index material_i * n_materials + material_j); symmetric.
struct PairParams {
  real e_star = 0;  //!< 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
  real g_star = 0;  //!< 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2
  real gamma_n = 0; //!< dimensionless damping giving the pair's restitution (restitution.hpp)
  real sqrt_st_over_sn = 0; //!< sqrt(S_t / S_n) = sqrt(4 G* / E*), for the tangential damping
  real mu = 0;              //!< sliding friction coefficient tan(phi)
  real mu_r = 0;            //!< rolling resistance coefficient tan(psi)
  real rolling_damping = 0; //!< eta_r, fraction of critical rolling damping
  RollingModel rolling = RollingModel::None;
};

//! Which code paths a scene needs; each picks a kernel instantiation (force_dispatch.hpp).
struct SceneFeatures {
  bool friction = false; //!< some pair has mu > 0
  bool damping = false;  //!< some pair has restitution < 1
  bool cdt = false;      //!< some pair uses CDT with mu_r > 0
  bool epsd = false;     //!< some pair uses EPSD with mu_r > 0
  bool moving_walls = false;
  RollingModels rolling() const { return (cdt ? kCdtBit : 0u) | (epsd ? kEpsdBit : 0u); }
};

} // namespace rolldem
