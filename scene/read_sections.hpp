//! The section readers: a TOML document (after the [quick] overlay) -> the scene it describes.
//! Every key is checked here (type, range, unknown keys, names and references); what needs the
//! particles of [generate] and [pack] is left to particle_sources.hpp, which the readers prepare
//! with the specs (scene.generate, scene.pack_file) and the source locations of its messages.
#pragma once
#include "scene/scene.hpp"
#include "scene/source_locations.hpp"

#include <toml++/toml.h>

#include <string>

namespace rolldem::scene {

struct SceneDescription {
  Scene scene;           //!< particles = the [[particles]] entries only
  SourceLocations where; //!< for the messages of particle_sources.hpp
};

//! Throws SceneError "<source>:<line>:<col>: <key path>: <why>" on the first problem.
SceneDescription read_sections(const toml::table& root, const std::string& source);

} // namespace rolldem::scene
