//! The physics of a stage (host only): the contact table, dt and materials a stage runs with,
//! the wall velocity ramp, the stage list, and the wall pressure of eq. (6).
#pragma once
#include "kernels/contact_table.hpp"
#include "kernels/wall_load.hpp"
#include "scene/scene.hpp"

namespace rolldem {

// Wall velocity factor of the start-up ramp: (1 - cos(pi t / T)) / 2 for t < T, then 1. Its
// derivative is continuous and bounded (pi / 2T), so the wall never jerks the pack.
double ramp_factor(double t, double ramp_time);
// Distance travelled by a wall of final speed 1 under that ramp after time t (exact integral).
double ramp_distance(double t, double ramp_time);
// Time at which the ramped wall has travelled `distance` at final speed `speed`.
double ramp_time_for_distance(double distance, double speed, double ramp_time);

// The scene's materials with a stage's (or variant's) overrides applied; throws SceneError
// for an override naming an unknown material.
scene::Scene with_overrides(const scene::Scene& scene,
                            const std::vector<scene::MaterialOverride>& overrides);

// The contact table a stage runs with: its overrides, its modulus scale, and, if frictionless,
// tan(phi) = tan(psi) = 0 for every pair.
ContactTable stage_contact_table(const scene::Scene& scene, const scene::Stage& stage);

//! The smallest Rayleigh time of the scene's particles with every Young's modulus x scale;
//! 0 for a hooke scene (it has no moduli: CDT's stick step is then dt itself).
double smallest_rayleigh_time(const scene::Scene& scene, double modulus_scale = 1);

//! contact_law = "hooke": the shortest collision time t_c = pi / sqrt(kn/m* - (gamma_n/2)^2) of
//! the scene's contacts, each material pair with the lightest particles of its two materials
//! (m* = m_a m_b / (m_a + m_b); a wall: m* = m_a), kn x scale. Throws SceneError for an
//! overdamped pair (gamma_n/2 >= sqrt(kn/m*): no collision time; give dt in seconds).
double smallest_collision_time(const scene::Scene& scene, double modulus_scale = 1);

// dt for a stage: explicit dt as given; "auto" = fraction x Rayleigh time at the stage's moduli
// (hertz) or dt_fraction x the smallest collision time (hooke, default t_c / 50).
double stage_dt(const scene::Scene& scene, const scene::Stage& stage);

// The stages to run: the scene's [[stages]], or one implicit stage of simulation.duration.
std::vector<scene::Stage> effective_stages(const scene::Scene& scene);

// Lateral pressure of eq. (6): P = (sum of contact forces pushing the wall back along -normal)
// / h_c, h_c the highest contact point's z; 0 when nothing touches the wall.
double wall_pressure(const WallLoad& load, const Vec3& normal);

// Index of the last stage that saves a pack, -1 if none (variants branch after it).
int last_pack_stage(const std::vector<scene::Stage>& stages);

} // namespace rolldem
