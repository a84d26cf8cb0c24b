//! The [profiles] table's reader (docs/scene-file.md, "Profiles"), kept apart from
//! read_sections.cpp, which calls it after [simulation] (the domain box gives the defaults).
#pragma once
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace rolldem::scene {

//! Reads [profiles] into `out` (absent: disabled). lo and hi default to the domain box along
//! the axis when simulation.domain_min/max are set (else they stay unset: the particles' extent
//! at the run's start); the cross-section is cross_section, else the box's extent across the
//! axis, and without either the section is refused at its header.
void read_profiles(const reader::Reporter& rep, const reader::Fields& top, const Simulation& sim,
                   ProfilesSection& out);

} // namespace rolldem::scene
