// The benchmarks' common work (bench/, `rolldem bench backends`): a scene's wall-pushing stage
// started from a settled pack, with the stage's physics (friction, the variant's rolling
// resistance, the wall at full speed from the first step: no ramp, so every timed step does the
// same work).
#pragma once
#include "kernels/simulation.hpp"
#include "scene/pack_io.hpp"
#include "scene/scene.hpp"
#include "setup/stage_physics.hpp"

#include <stdexcept>
#include <string>

namespace rolldem {

struct PushScene {
  scene::Scene scene; // the variant's materials, the pack's particles
  ContactTable table; // the push stage's contact table
  double dt = 0;      // the push stage's dt
  int wall = -1;      // index of the moving wall
  Vec3 wall_velocity{0, 0, 0};
};

inline PushScene load_push(const std::string& scene_path, const std::string& pack_path,
                           const std::string& variant) {
  const scene::Scene base = scene::parse_scene_file(scene_path, false);
  const scene::Stage* push = nullptr;
  for (const auto& st : base.stages)
    if (!st.move_wall.empty())
      push = &st;
  if (!push)
    throw std::runtime_error(scene_path + ": no stage moves a wall");
  std::vector<scene::MaterialOverride> overrides;
  bool found = base.variants.empty();
  for (const auto& v : base.variants)
    if (v.name == variant) {
      overrides = v.materials;
      found = true;
    }
  if (!found)
    throw std::runtime_error(scene_path + ": no variant " + variant);
  PushScene ps;
  ps.scene = with_overrides(base, overrides);
  ps.scene.particles = scene::read_pack(pack_path).particles;
  ps.table = stage_contact_table(ps.scene, *push);
  ps.dt = stage_dt(ps.scene, *push);
  for (size_t w = 0; w < ps.scene.walls.size(); ++w)
    if (ps.scene.walls[w].name == push->move_wall)
      ps.wall = static_cast<int>(w);
  ps.wall_velocity = {push->wall_velocity[0], push->wall_velocity[1], push->wall_velocity[2]};
  return ps;
}

// A small scene with the same physics and dt: only the spheres wholly at x <= x_max, with the
// moving wall (normal along -x) placed at x_max.
inline void slice_push(PushScene& ps, double x_max) {
  std::vector<scene::Particle> kept;
  for (const auto& p : ps.scene.particles)
    if (p.position[0] + p.radius <= x_max)
      kept.push_back(p);
  ps.scene.particles = kept;
  ps.scene.walls[ps.wall].point[0] = x_max;
}

// Switches a simulation built from ps.scene to the push: table, dt, moving wall.
template <class Exec, class P>
void start_push(Simulation<Exec, P>& sim, const PushScene& ps, const ContactTable& table) {
  sim.set_contact_table(table);
  sim.set_dt(ps.dt);
  if (ps.wall >= 0)
    sim.set_wall_velocity(ps.wall, ps.wall_velocity);
}
template <class Exec, class P>
void start_push(Simulation<Exec, P>& sim, const PushScene& ps) {
  start_push(sim, ps, ps.table);
}

} // namespace rolldem
