#include "contact_table.hpp"

namespace rolldem {

SceneFeatures features_of(const ContactTable& table) {
  SceneFeatures f;
  f.law = table.law;
  const bool hooke = table.law == ContactLawKind::Hooke;
  for (const auto& p : table.pairs) {
    f.friction |= p.mu > 0;
    // Hertz: sqrt_st_over_sn is a stiffness ratio; Hooke: gamma_t, a damping of its own.
    f.damping |= p.gamma_n > 0 || (hooke && p.hooke_gamma_t() > 0);
    f.cdt |= p.rolling == RollingModel::Cdt;
    f.epsd |= p.rolling == RollingModel::Epsd;
  }
  return f;
}

unsigned tangential_walls(const ContactTable& table, const WallSet& walls) {
  unsigned bits = 0;
  for (int w = 0; w < walls.n; ++w)
    for (int m = 0; m < table.n_materials; ++m) {
      const PairParams& p = table.at(m, walls.w[w].material);
      if (p.mu > 0 || (p.rolling != RollingModel::None && p.mu_r > 0))
        bits |= 1u << w;
    }
  return bits;
}

} // namespace rolldem
