#include "contact_table.hpp"

namespace rolldem {

SceneFeatures features_of(const ContactTable& table) {
  SceneFeatures f;
  for (const auto& p : table.pairs) {
    f.friction |= p.mu > 0;
    f.damping |= p.gamma_n > 0;
    f.cdt |= p.rolling == RollingModel::Cdt;
    f.epsd |= p.rolling == RollingModel::Epsd;
  }
  return f;
}

} // namespace rolldem
