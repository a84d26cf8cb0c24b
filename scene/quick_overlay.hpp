//! The [quick] overlay (the app's --quick): a table of the same shape as the scene that is
//! deep-merged onto it before the section readers run. Tables merge key by key, an array of
//! tables changes the entries with the same `name`, anything else replaces the value.
#pragma once
#include "scene/toml_reader.hpp"

namespace rolldem::scene {

//! Removes [quick] from `root`, merging it first when `apply`. Merged values are moved, so they
//! keep their place in the file and later messages about them point into [quick].
void apply_quick_overlay(toml::table& root, bool apply, const reader::Reporter& rep);

} // namespace rolldem::scene
