// `[simulation] accuracy = "reference" | "balanced" | "fast"`: the numerical settings a preset
// picks (dt, skin, precision; never a material property, which would change the physics), and
// the errors `rolldem bench error-vs-time` measured with them on its cases. The settings are
// points of the measured fronts (docs/results.md, "Validation and run time against error");
// the errors are those measurements (`rolldem bench error-vs-time`, full sweep, 2026-12-17: the
// retaining wall scored by 6-pack ensembles; errors are deterministic, so a rerun gives the
// same), printed by `rolldem run` so a user sees what the preset costs. Explicit dt_fraction or
// skin_fraction keys override a preset's.
#pragma once
#include <array>
#include <string_view>

namespace rolldem::scene {

struct MeasuredError {
  const char* case_name; //!< a case of rolldem bench error-vs-time
  double error;          //!< its error measure at the preset's settings
};

struct AccuracyPreset {
  const char* name;
  double dt_fraction;   //!< dt / Rayleigh time of the smallest particle
  double skin_fraction; //!< Verlet skin / smallest radius
  const char* precision;
  std::array<MeasuredError, 4> measured;
  double wall_noise_floor; //!< the retaining wall's noise floor (a 6-pack mean curve's)
};

inline constexpr std::array<AccuracyPreset, 3> kAccuracyPresets = {{
    {"reference",
     0.05,
     0.25,
     "double",
     {{{"rolling sphere CDT", 9.318e-05},
       {"rolling sphere EPSD", 2.742e-04},
       {"hertz collision", 9.171e-04},
       {"retaining wall", 0.0}}}, // it is the wall case's reference
     0.1023},
    {"balanced",
     0.2,
     0.25,
     "double",
     {{{"rolling sphere CDT", 9.624e-05},
       {"rolling sphere EPSD", 2.830e-04},
       {"hertz collision", 6.878e-03},
       {"retaining wall", 5.998e-02}}},
     0.1023},
    {"fast",
     0.35,
     0.25,
     "double",
     {{{"rolling sphere CDT", 1.687e-04},
       {"rolling sphere EPSD", 2.919e-04},
       {"hertz collision", 2.435e-02},
       {"retaining wall", 1.651e-01}}},
     0.1023},
}};

inline constexpr std::string_view kDefaultAccuracy = "balanced";

//! The preset of that name, or nullptr.
inline const AccuracyPreset* accuracy_preset(std::string_view name) {
  for (const auto& p : kAccuracyPresets)
    if (name == p.name)
      return &p;
  return nullptr;
}

} // namespace rolldem::scene
