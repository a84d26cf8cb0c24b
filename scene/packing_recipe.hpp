//! What decides a scene's saved pack, as text: the scene's TOML (after the [quick] overlay) in a
//! canonical form, without what does not touch the packing stages ([render],
//! [[probes]], [[variants]], [output]'s checkpoint and VTK keys) and without the stages after the
//! last one that saves the pack. Two scene files with the same recipe make the same pack (on one
//! backend and thread count), so a run may reuse the pack an earlier run saved
//! (app/run_checkpoint.hpp, pack_fingerprint); comments, key order and later stages do not matter.
#pragma once
#include "scene/toml_reader.hpp"

#include <string>

namespace rolldem::scene {

std::string packing_recipe(const toml::table& root);

} // namespace rolldem::scene
