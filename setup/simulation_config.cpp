#include "setup/simulation_config.hpp"

#include "setup/mixing_rules.hpp"
#include "setup/stage_physics.hpp"

#include "scene/read_groups.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace rolldem {

SimulationConfig simulation_config(const scene::Scene& scene) {
  if (scene.walls.size() > static_cast<size_t>(kMaxWalls))
    throw scene::SceneError(scene.source + ": at most " + std::to_string(kMaxWalls) + " walls");
  SimulationConfig c;
  const auto& sim = scene.simulation;
  c.gravity = {sim.gravity[0], sim.gravity[1], sim.gravity[2]};
  c.walls.n = static_cast<int>(scene.walls.size());
  for (int w = 0; w < c.walls.n; ++w) {
    const auto& sw = scene.walls[w];
    c.walls.w[w].point = {sw.point[0], sw.point[1], sw.point[2]};
    c.walls.w[w].normal = {sw.normal[0], sw.normal[1], sw.normal[2]};
    c.walls.w[w].velocity = {sw.velocity[0], sw.velocity[1], sw.velocity[2]};
    c.walls.w[w].material = scene.material_index(sw.material);
    c.labels.walls.push_back(sw.name);
  }
  for (const auto& m : scene.materials)
    c.density.push_back(m.density);
  if (sim.any_periodic())
    for (int d = 0; d < 3; ++d) {
      c.box.lo[d] = (*sim.domain_min)[d];
      c.box.length[d] = (*sim.domain_max)[d] - (*sim.domain_min)[d];
      c.box.axes |= sim.periodic[d] ? 1u << d : 0u;
    }
  auto& p = c.particles;
  const bool images =
      std::any_of(scene.particles.begin(), scene.particles.end(), [](const auto& q) {
        return q.image[0] != 0 || q.image[1] != 0 || q.image[2] != 0;
      });
  const bool any_fixed = std::any_of(scene.groups.begin(), scene.groups.end(),
                                     [](const scene::Group& g) { return g.fixed; });
  for (const auto& sp : scene.particles) {
    const int mi = scene.material_index(sp.material);
    bool fixed = false;
    for (const auto& g : scene.groups)
      fixed |= g.fixed && scene::in_group(g, sp);
    if (any_fixed)
      p.fixed.push_back(fixed ? 1 : 0);
    p.radius.push_back(sp.radius);
    p.position.push_back(sp.position);
    // A fixed particle is held at rest (docs/scene-file.md, "Groups and fixed particles").
    p.velocity.push_back(fixed ? Vec3d{0, 0, 0} : sp.velocity);
    p.angular_velocity.push_back(fixed ? Vec3d{0, 0, 0} : sp.angular_velocity);
    p.material.push_back(mi);
    if (images)
      p.image.push_back(sp.image);
    c.labels.particles.push_back(sp.name);
  }
  c.rayleigh_time = smallest_rayleigh_time(scene); // 0 for hooke: no moduli
  if (sim.dt)
    c.dt = *sim.dt;
  else if (sim.contact_law == scene::ContactLawKind::Hooke) // never the Rayleigh time
    c.dt = sim.dt_collision_fraction * smallest_collision_time(scene);
  else
    c.dt = sim.dt_rayleigh_fraction * c.rayleigh_time;
  c.skin_fraction = sim.skin_fraction;
  c.table = build_contact_table(scene);
  c.watchdog = watchdog_settings(scene);
  return c;
}

WatchdogSettings watchdog_settings(const scene::Scene& scene) {
  WatchdogSettings s;
  s.max_overlap_fraction = scene.simulation.max_overlap_fraction;
  if (scene.simulation.domain_min && scene.simulation.domain_max) {
    const auto &lo = *scene.simulation.domain_min, &hi = *scene.simulation.domain_max;
    s.domain_lo = {lo[0], lo[1], lo[2]};
    s.domain_hi = {hi[0], hi[1], hi[2]};
    return s;
  }
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  double v_max = 0, wall_v = 0;
  for (const auto& p : scene.particles) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.position[d] - p.radius);
      hi[d] = std::max(hi[d], p.position[d] + p.radius);
    }
    v_max = std::max(v_max, std::hypot(p.velocity[0], p.velocity[1], p.velocity[2]));
  }
  for (const auto& w : scene.walls) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], w.point[d]);
      hi[d] = std::max(hi[d], w.point[d]);
    }
    wall_v = std::max(wall_v, std::hypot(w.velocity[0], w.velocity[1], w.velocity[2]));
  }
  double duration = scene.simulation.duration, staged = 0;
  for (const auto& st : scene.stages) {
    staged += st.duration;
    wall_v =
        std::max(wall_v, std::hypot(st.wall_velocity[0], st.wall_velocity[1], st.wall_velocity[2]));
  }
  duration = std::max(duration, staged);
  const auto& g = scene.simulation.gravity;
  const double edge = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double margin =
      edge + (v_max + wall_v) * duration + 0.5 * std::hypot(g[0], g[1], g[2]) * duration * duration;
  s.domain_lo = {lo[0] - margin, lo[1] - margin, lo[2] - margin};
  s.domain_hi = {hi[0] + margin, hi[1] + margin, hi[2] + margin};
  return s;
}

} // namespace rolldem
