//! Warnings, not errors: values the section readers accept (they are positive and finite) but
//! that are implausible for a granular solid in SI units, most often a unit slip (a density of
//! 2.65 typed in g/cm^3 for 2650 kg/m^3 runs silently with a 30x smaller time step). Each is
//! "<source>:<line>:<col>: <key path>: <why>; <hint>?", kept in Scene::warnings; `rolldem run`
//! prints them to stderr before it runs. Internal to scene/ (parse_scene.cpp calls it).
#pragma once
#include "scene/scene.hpp"
#include "scene/source_locations.hpp"

#include <toml++/toml.h>

#include <string>
#include <vector>

namespace rolldem::scene {

//! The magnitudes a value may have without a warning (closed interval, SI units).
struct PlausibleRange {
  double lo, hi;
  bool contains(double x) const { return x >= lo && x <= hi; }
};

inline constexpr PlausibleRange kPlausibleDensity{100, 25000};      // kg/m^3
inline constexpr PlausibleRange kPlausibleYoungsModulus{1e4, 1e13}; // Pa
inline constexpr PlausibleRange kPlausibleRadius{1e-7, 10};         // m

//! The warnings for `root` (after the [quick] overlay, already read without error into
//! `scene`, its particle sources added; `where` as they left it): materials' density and
//! youngs_modulus, [[particles]] radius, [generate] diameters (as radii) and [pack] radii.
std::vector<std::string> plausibility_warnings(const toml::table& root, const Scene& scene,
                                               const SourceLocations& where);

} // namespace rolldem::scene
