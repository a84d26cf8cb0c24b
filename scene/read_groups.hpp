//! The [[groups]] tables' reader (docs/scene-file.md, "Groups and fixed particles"), kept apart
//! from read_sections.cpp, which calls it once the materials are read.
#pragma once
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace rolldem::scene {

//! Reads every [[groups]] entry into scene.groups: a name, the selectors (material, region) and
//! what the group is (fixed). Membership is decided on the particles at the run's start
//! (group_members), once the pack or [generate] has made them.
void read_groups(const reader::Reporter& rep, const reader::Fields& top, Scene& scene);

//! Whether particle p belongs to group g (every selector given must hold).
bool in_group(const Group& g, const Particle& p);

} // namespace rolldem::scene
