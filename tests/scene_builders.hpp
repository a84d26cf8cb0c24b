// Building blocks of the programmatic test scenes: the paper's glass (2500 kg/m^3, 3 GPa,
// nu = 0.25) with chosen contact properties, and plane walls.
#pragma once
#include "scene/scene.hpp"

#include <string>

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

}  // namespace rolldem::test
