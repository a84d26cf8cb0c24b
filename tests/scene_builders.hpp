// Building blocks of the programmatic test scenes: the paper's glass (2500 kg/m^3, 3 GPa,
// nu = 0.25) with chosen contact properties, plane walls and boxes of them, single spheres, and
// random clouds (the [generate] cloud of the scene format).
#pragma once
#include "scene/generate_particles.hpp"
#include "scene/scene.hpp"

#include <random>
#include <string>
#include <vector>

namespace rolldem::test {

inline scene::Material glass_material(const std::string& name, double restitution,
                                      double friction_deg, double rolling_deg,
                                      scene::RollingModel model = scene::RollingModel::None) {
  scene::Material m;
  m.name = name;
  m.density = 2500;
  m.youngs_modulus = 3e9;
  m.poisson_ratio = 0.25;
  m.restitution = restitution;
  m.friction_angle_deg = friction_deg;
  m.rolling_angle_deg = rolling_deg;
  m.rolling_model = model;
  return m;
}

inline scene::Wall plane_wall(const std::string& name, scene::Vec3d point, scene::Vec3d normal,
                              const std::string& material) {
  scene::Wall w;
  w.name = name;
  w.point = point;
  w.normal = normal;
  w.material = material;
  return w;
}

inline scene::Particle ball(double radius, scene::Vec3d position, scene::Vec3d velocity,
                            const std::string& material) {
  scene::Particle p;
  p.radius = radius;
  p.position = position;
  p.velocity = velocity;
  p.material = material;
  return p;
}

// A scene with these materials, no walls, no particles, and gravity g (default: none).
inline scene::Scene empty_scene(const std::vector<scene::Material>& materials,
                                scene::Vec3d gravity = {0, 0, 0}) {
  scene::Scene s;
  s.source = "test";
  s.name = "test";
  s.simulation.gravity = gravity;
  s.materials = materials;
  return s;
}

// The faces of the box [lo, hi] as plane walls facing inwards: floor, the four sides, and the
// lid if `closed`.
inline std::vector<scene::Wall> box_walls(scene::Vec3d lo, scene::Vec3d hi,
                                          const std::string& material, bool closed) {
  std::vector<scene::Wall> w = {plane_wall("floor", lo, {0, 0, 1}, material),
                                plane_wall("left", lo, {1, 0, 0}, material),
                                plane_wall("right", hi, {-1, 0, 0}, material),
                                plane_wall("front", lo, {0, 1, 0}, material),
                                plane_wall("back", hi, {0, -1, 0}, material)};
  if (closed) w.push_back(plane_wall("lid", hi, {0, 0, -1}, material));
  return w;
}

// `count` non-overlapping spheres of diameters uniform in [d_min, d_max] filling the region
// from its bottom (scene/generate_particles.hpp), at rest.
inline std::vector<scene::Particle> cloud(int count, double d_min, double d_max,
                                          scene::Vec3d region_min, scene::Vec3d region_max,
                                          const std::string& material, unsigned long long seed) {
  scene::Generate g;
  g.enabled = true;
  g.material = material;
  g.count = count;
  g.seed = seed;
  g.diameter_min = d_min;
  g.diameter_max = d_max;
  g.region_min = region_min;
  g.region_max = region_max;
  return scene::generate_particles(g);
}

// Random velocities, each component uniform in [-speed, speed] (a "gas").
inline void randomise_velocities(std::vector<scene::Particle>& ps, double speed,
                                 unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-speed, speed);
  for (auto& p : ps)
    for (double& c : p.velocity) c = u(rng);
}

}  // namespace rolldem::test
