#include "setup/stage_physics.hpp"

#include "kernels/time_step.hpp"
#include "setup/mixing_rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace rolldem {

double ramp_factor(double t, double ramp_time) {
  if (ramp_time <= 0 || t >= ramp_time)
    return 1;
  if (t <= 0)
    return 0;
  return 0.5 * (1 - std::cos(M_PI * t / ramp_time));
}

double ramp_distance(double t, double ramp_time) {
  if (t <= 0)
    return 0;
  if (ramp_time <= 0)
    return t;
  if (t >= ramp_time)
    return t - 0.5 * ramp_time;
  return 0.5 * (t - ramp_time / M_PI * std::sin(M_PI * t / ramp_time));
}

double ramp_time_for_distance(double distance, double speed, double ramp_time) {
  const double d = distance / speed; // distance at unit speed
  if (ramp_time <= 0)
    return d;
  if (d >= 0.5 * ramp_time)
    return d + 0.5 * ramp_time;
  double lo = 0, hi = ramp_time; // ramp_distance is monotonic: bisect inside the ramp
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ramp_distance(mid, ramp_time) < d ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

scene::Scene with_overrides(const scene::Scene& scene,
                            const std::vector<scene::MaterialOverride>& overrides) {
  scene::Scene out = scene;
  for (const auto& ov : overrides) {
    const int m = out.material_index(ov.name);
    if (m < 0)
      throw scene::SceneError(scene.source + ": override of unknown material \"" + ov.name + "\"");
    auto& mat = out.materials[m];
    if (ov.friction_angle_deg)
      mat.friction_angle_deg = *ov.friction_angle_deg;
    if (ov.rolling_angle_deg)
      mat.rolling_angle_deg = *ov.rolling_angle_deg;
    if (ov.restitution)
      mat.restitution = *ov.restitution;
    if (ov.rolling_model)
      mat.rolling_model = *ov.rolling_model;
    // An interaction that fixed this material's angles keeps them (it is more specific).
  }
  return out;
}

ContactTable stage_contact_table(const scene::Scene& scene, const scene::Stage& stage) {
  scene::Scene s = with_overrides(scene, stage.materials);
  for (auto& m : s.materials) { // hooke: the springs (an interaction's are not scaled)
    m.youngs_modulus *= stage.modulus_scale;
    m.kn *= stage.modulus_scale;
    m.kt *= stage.modulus_scale;
  }
  ContactTable table = build_contact_table(s);
  if (stage.frictionless)
    for (auto& p : table.pairs) {
      p.mu = 0;
      p.mu_r = 0;
      p.rolling = RollingModel::None;
    }
  return table;
}

double smallest_rayleigh_time(const scene::Scene& scene, double modulus_scale) {
  if (scene.simulation.contact_law == scene::ContactLawKind::Hooke)
    return 0;
  double t = std::numeric_limits<double>::infinity();
  for (const auto& p : scene.particles) {
    const auto& m = scene.materials[scene.material_index(p.material)];
    t = std::min(
        t, rayleigh_time(p.radius, m.density, m.youngs_modulus * modulus_scale, m.poisson_ratio));
  }
  return t;
}

double smallest_collision_time(const scene::Scene& scene, double modulus_scale) {
  scene::Scene scaled = scene;
  for (auto& m : scaled.materials) {
    m.kn *= modulus_scale;
    m.kt *= modulus_scale;
  }
  const ContactTable table = build_contact_table(scaled);
  const int n = table.n_materials;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> lightest(n, inf); // per material, of its particles
  for (const auto& p : scene.particles) {
    const int m = scene.material_index(p.material);
    lightest[m] = std::min(lightest[m], scene.materials[m].density * 4.0 / 3.0 * M_PI * p.radius *
                                            p.radius * p.radius);
  }
  double t = inf;
  auto consider = [&](int a, int b, double m_star) {
    const PairParams& pp = table.at(a, b);
    const double half_gamma = 0.5 * pp.hooke_gamma_n();
    const double w2 = pp.kn() / m_star - half_gamma * half_gamma;
    if (!(w2 > 0))
      throw scene::SceneError(
          scene.source + ": materials \"" + scene.materials[a].name + "\" and \"" +
          scene.materials[b].name +
          "\" are overdamped for their lightest particles (gamma_n / 2 = " +
          std::to_string(half_gamma) +
          " 1/s >= sqrt(kn / m*) = " + std::to_string(std::sqrt(pp.kn() / m_star)) +
          " 1/s): no collision time for dt = \"auto\"; give [simulation] dt in seconds");
    t = std::min(t, M_PI / std::sqrt(w2));
  };
  for (int a = 0; a < n; ++a) {
    if (!(lightest[a] < inf))
      continue;
    for (int b = a; b < n; ++b)
      if (lightest[b] < inf)
        consider(a, b, lightest[a] * lightest[b] / (lightest[a] + lightest[b]));
    for (const auto& w : scene.walls)
      consider(a, scene.material_index(w.material), lightest[a]);
  }
  return t;
}

double stage_dt(const scene::Scene& scene, const scene::Stage& stage) {
  if (scene.simulation.dt)
    return *scene.simulation.dt;
  if (scene.simulation.contact_law == scene::ContactLawKind::Hooke)
    return scene.simulation.dt_collision_fraction *
           smallest_collision_time(scene, stage.modulus_scale);
  return scene.simulation.dt_rayleigh_fraction * smallest_rayleigh_time(scene, stage.modulus_scale);
}

std::vector<scene::Stage> effective_stages(const scene::Scene& scene) {
  if (!scene.stages.empty())
    return scene.stages;
  scene::Stage s;
  s.name = "run";
  s.until = scene::Stage::Until::Time;
  s.duration = scene.simulation.duration;
  return {s};
}

double wall_pressure(const WallLoad& load, const Vec3& normal) {
  if (load.contacts == 0 || !(load.max_contact_z > 0))
    return 0;
  return -dot(load.force, normal) / load.max_contact_z;
}

int last_pack_stage(const std::vector<scene::Stage>& stages) {
  int k = -1;
  for (int i = 0; i < static_cast<int>(stages.size()); ++i)
    if (!stages[i].save_pack.empty())
      k = i;
  return k;
}

} // namespace rolldem
