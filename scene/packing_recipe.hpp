//! What decides a scene's saved pack, as text: the scene's TOML (after the [quick] overlay) in
//! toml++'s canonical form, without the tables that do not touch the packing stages ([output],
//! [render], [[probes]], [[variants]]) and without the stages after the last one that saves the
//! pack. Two scene files with the same recipe make the same pack, so a run may reuse the pack an
//! earlier run saved (app/pack_reuse.hpp); comments, key order and later stages do not matter.
#pragma once
#include "scene/toml_reader.hpp"

#include <string>

namespace rolldem::scene {

std::string packing_recipe(const toml::table& root);

} // namespace rolldem::scene
