#include "setup/state_pack.hpp"

namespace rolldem {

std::vector<scene::Particle> scene_particles(const std::vector<ParticleState>& state,
                                             const scene::Scene& scene) {
  std::vector<scene::Particle> out(state.size());
  for (size_t k = 0; k < state.size(); ++k) {
    const ParticleState& s = state[k];
    auto& q = out[k];
    q.name = scene.particles[s.id].name;
    q.material = scene.materials[s.material].name;
    q.radius = s.radius;
    q.position = s.position;
    q.velocity = s.velocity;
    q.angular_velocity = s.angular_velocity;
    q.image = s.image; // a periodic run's image counters (packs carry them when non-zero)
  }
  return out;
}

scene::Pack state_pack(const scene::Scene& scene, double time,
                       const std::vector<ParticleState>& state,
                       const std::vector<Vec3>& wall_points) {
  scene::Pack pack;
  pack.scene_name = scene.name;
  pack.time = time;
  pack.particles = scene_particles(state, scene);
  for (size_t w = 0; w < scene.walls.size() && w < wall_points.size(); ++w) {
    const Vec3 p = wall_points[w];
    pack.walls.push_back({scene.walls[w].name, {p.x, p.y, p.z}});
  }
  return pack;
}

scene::Pack failure_pack(const WatchdogGoodState& good, const scene::Scene& scene) {
  return state_pack(scene, good.time, good.particles, good.wall_points);
}

} // namespace rolldem
