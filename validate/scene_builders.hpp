// Building blocks of the programmatic scenes of the tests and of `rolldem validate`: the paper's
// glass (2500 kg/m^3, 3 GPa, nu = 0.25) with chosen contact properties, plane walls and boxes of
// them, single spheres, random clouds (the [generate] cloud of the scene format), a small box of
// colliding spheres.
#pragma once
#include "scene/generate_particles.hpp"
#include "scene/scene.hpp"

#include <random>
#include <string>
#include <vector>

namespace rolldem::validation {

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
  std::vector<scene::Wall> w = {
      plane_wall("floor", lo, {0, 0, 1}, material), plane_wall("left", lo, {1, 0, 0}, material),
      plane_wall("right", hi, {-1, 0, 0}, material), plane_wall("front", lo, {0, 1, 0}, material),
      plane_wall("back", hi, {0, -1, 0}, material)};
  if (closed)
    w.push_back(plane_wall("lid", hi, {0, 0, -1}, material));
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
    for (double& c : p.velocity)
      c = u(rng);
}

// 6 x 6 x 9 polydisperse spheres (r 0.75..1.25 mm) on a jittered 2.6 mm lattice in an open box,
// with random velocities (~0.5 m/s) and spins so that they collide with each other and the
// walls within a few thousand steps; half CDT, half EPSD (mixed policy), friction on.
inline scene::Scene falling_box() {
  scene::Scene s;
  s.source = "test";
  s.name = "box";
  s.materials = {glass_material("cdt", 0.75, 30, 20, scene::RollingModel::Cdt),
                 glass_material("epsd", 0.75, 30, 15, scene::RollingModel::Epsd),
                 glass_material("wall", 0.8, 25, 0)};
  scene::Interaction in; // the two rolling models meet: the pair needs an explicit model
  in.materials = {"cdt", "epsd"};
  in.rolling_model = scene::RollingModel::Epsd;
  s.interactions = {in};
  const double a = 2.6e-3, l = 6 * a;
  s.walls = {plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "wall"),
             plane_wall("left", {0, 0, 0}, {1, 0, 0}, "wall"),
             plane_wall("right", {l, 0, 0}, {-1, 0, 0}, "wall"),
             plane_wall("front", {0, 0, 0}, {0, 1, 0}, "wall"),
             plane_wall("back", {0, l, 0}, {0, -1, 0}, "wall")};
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1), rad(0.75e-3, 1.25e-3);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        scene::Particle p;
        p.radius = rad(rng);
        const double slack = 0.5 * a - p.radius - 0.02e-3; // jitter that keeps it clear
        p.position = {a * (i + 0.5) + slack * u(rng), a * (j + 0.5) + slack * u(rng),
                      a * (k + 0.5) + slack * u(rng)};
        p.velocity = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
        p.angular_velocity = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
        p.material = (i + j + k) % 2 ? "cdt" : "epsd";
        s.particles.push_back(p);
      }
  return s;
}

// 200 spheres, diameters 1.5..2.5 mm, dropped from rest into a 20 x 20 mm box (a few mm fall),
// E = 30 MPa (the quick settings of the retaining wall), friction 30 deg, psi 30 deg (or a
// frictionless one for model None).
inline scene::Scene pack_scene(scene::RollingModel model, double dt_fraction, int count = 200) {
  const bool rough = model != scene::RollingModel::None;
  auto glass = glass_material("glass", 0.75, rough ? 30 : 0, rough ? 30 : 0, model);
  glass.youngs_modulus = 3e7;
  scene::Scene s = empty_scene({glass}, {0, 0, -9.81});
  const scene::Vec3d lo{0, 0, 0}, hi{0.02, 0.02, 0.05};
  s.walls = box_walls(lo, hi, "glass", false);
  s.particles = cloud(count, 1.5e-3, 2.5e-3, lo, hi, "glass", 7);
  s.simulation.dt_rayleigh_fraction = dt_fraction;
  s.simulation.duration = 0.1;
  return s;
}

// 64 spheres, diameters 1.6..2.4 mm, in a closed 10 mm box, random velocities up to 1 m/s per
// component, no gravity; e and friction as given.
inline scene::Scene gas_box(double e, double friction_deg, double psi, scene::RollingModel model) {
  scene::Scene s = empty_scene({glass_material("glass", e, friction_deg, psi, model)});
  const scene::Vec3d lo{0, 0, 0}, hi{0.01, 0.01, 0.01};
  s.walls = box_walls(lo, hi, "glass", true);
  s.particles = cloud(64, 1.6e-3, 2.4e-3, lo, hi, "glass", 11);
  randomise_velocities(s.particles, 1.0, 12);
  s.simulation.duration = 1;
  return s;
}

} // namespace rolldem::validation
