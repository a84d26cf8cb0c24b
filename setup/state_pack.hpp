//! States copied back from a Simulation as scene data: particles named again (the scene's name
//! of each id, materials by name) and packs (scene/pack_io.hpp) to write.
#pragma once
#include "kernels/simulation_config.hpp"
#include "kernels/watchdog_rules.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"

#include <vector>

namespace rolldem {

//! A state from Simulation::snapshot as the scene's particles.
std::vector<scene::Particle> scene_particles(const std::vector<ParticleState>& state,
                                             const scene::Scene& scene);

//! A pack of `scene` at `time`: the particles and each wall's point (walls move).
scene::Pack state_pack(const scene::Scene& scene, double time,
                       const std::vector<ParticleState>& state,
                       const std::vector<Vec3>& wall_points);

//! The watchdog's last good state as a pack (the app's failure_state.csv).
scene::Pack failure_pack(const WatchdogGoodState& good, const scene::Scene& scene);

} // namespace rolldem
