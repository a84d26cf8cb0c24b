// The paper's Fig. 1 case as a test scene, with its exact solution: a sphere (r = 1 cm,
// rho = 2500, E = 3 GPa, nu = 0.25, e = 0.75, sliding friction 30 deg) launched along a floor at
// v0 = 1 m/s without spin, under gravity, with rolling resistance psi (CDT or EPSD).
//
// Exact solution (rigid sphere, F_n = m g, rolling moment mu_r r F_n opposing the spin):
//   sliding  dv/dt = -mu g,  dw/dt = 5/2 (mu - mu_r) g / r  until v = w r:
//            t1 = v0 / (g (mu + 5/2 (mu - mu_r))),  v1 = v0 - mu g t1,  s1 = v0 t1 - mu g t1^2 / 2
//   rolling  a = g mu_r / 1.4 (= g mu_r / (1 + I/(m r^2))):  s2 = v1^2 / (2 a),  t2 = v1 / a.
#pragma once
#include "scene/scene.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace rolldem::validation::fig1 {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180;
inline constexpr double kR = 0.01, kRho = 2500, kE = 3e9, kNu = 0.25, kG = 9.81, kV0 = 1.0;
inline const double kMass = kRho * 4.0 / 3.0 * kPi * kR * kR * kR;
inline const double kK = 4.0 / 3.0 * (1 / (2 * (1 - kNu * kNu) / kE)) * std::sqrt(kR);
inline const double kDeltaEq = std::pow(kMass * kG / kK, 2.0 / 3.0); // start at rest vertically
inline const double kMu = std::tan(30 * kDeg);

struct Exact {
  double t1, v1, s1, a, t_stop, s;
};
inline Exact exact(double psi_deg) {
  const double mu_r = std::tan(psi_deg * kDeg);
  Exact e;
  e.t1 = kV0 / (kG * (kMu + 2.5 * (kMu - mu_r)));
  e.v1 = kV0 - kMu * kG * e.t1;
  e.s1 = kV0 * e.t1 - 0.5 * kMu * kG * e.t1 * e.t1;
  e.a = kG * mu_r / 1.4;
  e.t_stop = e.t1 + e.v1 / e.a;
  e.s = e.s1 + e.v1 * e.v1 / (2 * e.a);
  return e;
}

inline scene::Material material(const std::string& name, double psi_deg,
                                scene::RollingModel model) {
  scene::Material m;
  m.name = name;
  m.density = kRho;
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.restitution = 0.75;
  m.friction_angle_deg = 30;
  m.rolling_angle_deg = psi_deg;
  m.rolling_model = model;
  return m;
}

// One sphere per psi, 0.1 m apart in y (they never meet), each with its own sphere-floor pair.
inline scene::Scene fig1_scene(const std::vector<double>& psis, scene::RollingModel model) {
  scene::Scene s;
  s.source = "test";
  s.name = "rolling_sphere";
  s.simulation.gravity = {0, 0, -kG};
  s.materials = {material("floor", 0, model)};
  scene::Wall w;
  w.name = "floor";
  w.material = "floor";
  s.walls = {w};
  for (size_t k = 0; k < psis.size(); ++k) {
    const std::string name = "psi" + std::to_string(k);
    s.materials.push_back(material(name, psis[k], model));
    scene::Interaction in; // the pair value is exactly psi (the mixing rule would average)
    in.materials = {name, "floor"};
    in.rolling_angle_deg = psis[k];
    s.interactions.push_back(in);
    scene::Particle p;
    p.name = name;
    p.radius = kR;
    p.position = {0, 0.1 * k, kR - kDeltaEq};
    p.velocity = {kV0, 0, 0};
    p.material = name;
    s.particles.push_back(p);
  }
  return s;
}

// One sphere of the Fig. 1 kind resting on the floor (v0 = 0), psi, with gravity tilted by
// `slope` about y (a floor inclined by `slope`, downhill +x).
inline scene::Scene sphere_on_plane(scene::RollingModel model, double psi, double slope_deg) {
  scene::Scene s = fig1_scene({psi}, model);
  const double th = slope_deg * kDeg, g = kG;
  s.simulation.gravity = {g * std::sin(th), 0, -g * std::cos(th)};
  auto& p = s.particles[0];
  p.velocity = {0, 0, 0};
  // Hertz equilibrium under the normal component of gravity.
  p.position[2] = kR - std::pow(kMass * g * std::cos(th) / kK, 2.0 / 3.0);
  return s;
}

} // namespace rolldem::validation::fig1
