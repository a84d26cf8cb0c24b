//! The load on one wall, summed over the particles that touch it on a recording step.
#pragma once
#include "types.hpp"

namespace rolldem {

struct WallLoad {
  Vec3 force{0, 0, 0};    //!< sum of the contact forces the particles exert on the wall [N]
  real max_contact_z = 0; //!< highest contact point's z [m] (0 if no contact)
  int contacts = 0;
};

} // namespace rolldem
