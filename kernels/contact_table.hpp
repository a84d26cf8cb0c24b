//! The host-side table of pair parameters a Simulation is given (setup/mixing_rules.hpp builds
//! it from a scene) and the kernel features it implies. Plain data: no scene types.
#pragma once
#include "pair_params.hpp"
#include "walls.hpp"

#include <vector>

namespace rolldem {

//! n_materials^2 entries, symmetric; copied to the device as a flat View.
struct ContactTable {
  ContactLawKind law =
      ContactLawKind::Hertz; //!< which law's reading of PairParams (pair_params.hpp)
  int n_materials = 0;
  std::vector<PairParams> pairs;
  const PairParams& at(int a, int b) const { return pairs[a * n_materials + b]; }
};

//! Which code paths the table needs (moving walls are the Simulation's to add).
SceneFeatures features_of(const ContactTable& table);

//! Bit w: wall w has friction or rolling resistance against some material, so its contacts
//! need the full law and a history; the others run the normal force only (particle_forces.hpp).
unsigned tangential_walls(const ContactTable& table, const WallSet& walls);

} // namespace rolldem
