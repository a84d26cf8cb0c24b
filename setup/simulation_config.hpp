//! The setup layer: a parsed scene becomes the plain SimulationConfig the kernels take, and
//! states copied back from a Simulation become scene particles again (names, materials by name).
//! Host only; the one place where scene/ and kernels/ meet.
#pragma once
#include "kernels/simulation_config.hpp"
#include "scene/scene.hpp"

#include <vector>

namespace rolldem {

//! The scene as it starts (no stage applied): its particles, materials' densities, walls,
//! gravity, dt (explicit, or dt_rayleigh_fraction x the smallest Rayleigh time), skin, the
//! contact table of its mixing rules, watchdog limits and names. Throws scene::SceneError
//! (too many walls, conflicting rolling models).
SimulationConfig simulation_config(const scene::Scene& scene);

//! simulation.max_overlap_fraction, and simulation.domain_min/max or else the automatic domain:
//! the bounding box of the particles (spheres) and the wall points, enlarged on every side by
//! its longest edge plus the farthest a particle could fly in the run, v T + |g| T^2 / 2 (v the
//! largest initial particle speed plus the largest wall speed, T the total duration).
WatchdogSettings watchdog_settings(const scene::Scene& scene);

} // namespace rolldem
