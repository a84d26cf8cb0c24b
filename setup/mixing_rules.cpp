#include "setup/mixing_rules.hpp"

#include "kernels/restitution.hpp"

#include <cmath>

namespace rolldem {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Two springs in series, each body's half of its own material's contact: 2 ka kb / (ka + kb),
// so that two equal materials give their own k (the linear analogue of 1/E* = sum).
double series(double ka, double kb) {
  return ka + kb > 0 ? 2 * ka * kb / (ka + kb) : 0.0;
}
} // namespace

ContactTable build_contact_table(const scene::Scene& scene) {
  ContactTable table;
  const bool hooke = scene.simulation.contact_law == scene::ContactLawKind::Hooke;
  table.law = hooke ? ContactLawKind::Hooke : ContactLawKind::Hertz;
  const auto& mats = scene.materials;
  const int n = static_cast<int>(mats.size());
  table.n_materials = n;
  table.pairs.resize(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      const auto& ma = mats[a];
      const auto& mb = mats[b];
      double restitution = 0.5 * (ma.restitution + mb.restitution);
      double tan_phi = 0.5 * (std::tan(ma.friction_angle_deg * kDegToRad) +
                              std::tan(mb.friction_angle_deg * kDegToRad));
      double tan_psi = 0.5 * (std::tan(ma.rolling_angle_deg * kDegToRad) +
                              std::tan(mb.rolling_angle_deg * kDegToRad));
      double eta_r = 0.5 * (ma.rolling_damping_ratio + mb.rolling_damping_ratio);
      // hooke: springs in series, dampings (per unit m*) averaged.
      double kn = series(ma.kn, mb.kn), kt = series(ma.kt, mb.kt);
      double gamma_n = 0.5 * (ma.gamma_n + mb.gamma_n), gamma_t = 0.5 * (ma.gamma_t + mb.gamma_t);
      // A side with psi = 0 does not vote on the model; two different models need an override.
      scene::RollingModel model = ma.rolling_angle_deg > 0 ? ma.rolling_model : mb.rolling_model;
      bool model_conflict = ma.rolling_angle_deg > 0 && mb.rolling_angle_deg > 0 &&
                            ma.rolling_model != mb.rolling_model;
      for (const auto& ov : scene.interactions) {
        const int ia = scene.material_index(ov.materials[0]);
        const int ib = scene.material_index(ov.materials[1]);
        if (!((ia == a && ib == b) || (ia == b && ib == a)))
          continue;
        if (ov.restitution)
          restitution = *ov.restitution;
        if (ov.friction_angle_deg)
          tan_phi = std::tan(*ov.friction_angle_deg * kDegToRad);
        if (ov.rolling_angle_deg)
          tan_psi = std::tan(*ov.rolling_angle_deg * kDegToRad);
        if (ov.rolling_model) {
          model = *ov.rolling_model;
          model_conflict = false;
        }
        // As LAMMPS's NULL: an omitted kt follows a given kn, an omitted gamma_t a given gamma_n.
        if (ov.kn) {
          kn = *ov.kn;
          kt = 2.0 / 7.0 * kn;
        }
        if (ov.kt)
          kt = *ov.kt;
        if (ov.gamma_n) {
          gamma_n = *ov.gamma_n;
          gamma_t = 0.5 * gamma_n;
        }
        if (ov.gamma_t)
          gamma_t = *ov.gamma_t;
      }
      if (model_conflict)
        throw scene::SceneError(scene.source + ": materials \"" + ma.name + "\" and \"" + mb.name +
                                "\" use different rolling models: add an [[interactions]] entry "
                                "with rolling_model for this pair");
      PairParams p;
      if (hooke) { // the law's four fields read as kn, kt, gamma_n, gamma_t (pair_params.hpp)
        p.e_star = kn;
        p.g_star = kt;
        p.gamma_n = gamma_n;
        p.sqrt_st_over_sn = gamma_t;
        p.limit_damping = scene.simulation.limit_damping ? 1 : 0;
      } else {
        p.e_star = 1.0 / ((1 - ma.poisson_ratio * ma.poisson_ratio) / ma.youngs_modulus +
                          (1 - mb.poisson_ratio * mb.poisson_ratio) / mb.youngs_modulus);
        p.g_star = 1.0 / (2 * (2 - ma.poisson_ratio) * (1 + ma.poisson_ratio) / ma.youngs_modulus +
                          2 * (2 - mb.poisson_ratio) * (1 + mb.poisson_ratio) / mb.youngs_modulus);
        p.gamma_n = damping_for_restitution(restitution);
        p.sqrt_st_over_sn = std::sqrt(4 * p.g_star / p.e_star);
      }
      p.mu = tan_phi;
      p.mu_r = tan_psi;
      p.rolling_damping = eta_r;
      p.rolling = tan_psi > 0 ? model : RollingModel::None;
      table.pairs[a * n + b] = p;
      table.pairs[b * n + a] = p;
    }
  }
  return table;
}

} // namespace rolldem
