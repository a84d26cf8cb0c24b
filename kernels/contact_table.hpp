// Per material-pair contact parameters, built once on the host from the scene and
// captured by the kernels as a flat View indexed by (material_i * n_materials + material_j).
#pragma once
#include "types.hpp"
#include "scene/scene.hpp"
#include <vector>

namespace rolldem {

enum RollingKind : int { kRollingNone = 0, kRollingCdt = 1, kRollingEpsd = 2 };

struct PairParams {
  real e_star = 0;           // effective Young's modulus: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
  real g_star = 0;           // effective shear modulus: 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2
  real gamma_n = 0;          // dimensionless damping giving the pair's restitution (restitution.hpp)
  real sqrt_st_over_sn = 0;  // sqrt(S_t / S_n) = sqrt(4 G* / E*), for the tangential damping
  real mu = 0;               // sliding friction coefficient tan(phi)
  real mu_r = 0;             // rolling resistance coefficient tan(psi)
  real rolling_damping = 0;  // EPSD: eta_r, fraction of critical rolling damping
  int rolling = kRollingNone;
};

// Which code paths a scene needs; each picks a kernel instantiation (kernels/force_dispatch.hpp).
struct SceneFeatures {
  bool friction = false;   // some pair has mu > 0
  bool damping = false;    // some pair has restitution < 1
  bool cdt = false;        // some pair uses CDT with mu_r > 0
  bool epsd = false;       // some pair uses EPSD with mu_r > 0
  bool moving_walls = false;
};

// Host-side table: n_materials^2 entries, symmetric.
struct ContactTable {
  int n_materials = 0;
  std::vector<PairParams> pairs;
  const PairParams& at(int a, int b) const { return pairs[a * n_materials + b]; }
};

// Mixing rules (docs/scene-file.md): E*, G* from both materials' elastic constants (Hertz-Mindlin);
// restitution, tan(phi), tan(psi), eta_r are the arithmetic means of the two materials' values;
// the rolling model must agree unless one side has psi = 0; [[interactions]] override any of them.
ContactTable build_contact_table(const scene::Scene& scene);

SceneFeatures features_of(const ContactTable& table);

}  // namespace rolldem
