// Binary collisions under contact_law = "hooke" (LAMMPS gran/hooke/history), measured through
// Simulation, against the linear spring-dashpot's exact solution. Head on: the overlap obeys
// delta'' + gamma_n delta' + (kn/m*) delta = 0 (gamma_n per unit effective mass, as LAMMPS), so
// the contact lasts t_c = pi / omega_d, omega_d = sqrt(kn/m* - (gamma_n/2)^2), and the
// restitution is exp(-gamma_n t_c / 2). With limit_damping (F_n >= 0) the force reaches zero
// before the overlap does (hooke_limited below). Oblique, sticking (large mu): the contact
// point's tangential velocity u obeys m_t u' = -kt xi - m* gamma_t u with 1/m_t = 1/m* +
// r_i^2/I_i + r_j^2/I_j = 3.5/m* for any two solid spheres, so with kt = 2/7 kn and
// gamma_t = 2/7 gamma_n it follows the normal motion exactly: u ends at -e u0 (-u0 undamped),
// and |F_t| / F_n stays (2/7) u0 / v_n, under mu. Used by tests/test_hooke.cpp and
// `rolldem validate` (validate/validation_suite.cpp).
#pragma once
#include "collision.hpp"

#include <cmath>

namespace rolldem::validation {

//! One Hooke collision: the pair's law and the two spheres (glass density 2500 kg/m^3).
struct HookeCase {
  //! N/m: stiff, so that the normal turns by little during an oblique contact (it turns by
  //! about v_t t_c / (r1 + r2), which mixes v_n into the tangential rebound: ~4e-4 here).
  double kn = 1e7;
  double kt = 2e7 / 7; //!< N/m (LAMMPS's default 2/7 kn)
  double gamma_n = 0;  //!< 1/s
  double gamma_t = 0;  //!< 1/s
  double mu = 0;       //!< tan(phi)
  bool limit_damping = false;
  double r1 = 1e-3, r2 = 1e-3;
  double v_n = 1.0; //!< approach speed along x [m/s]
  double v_t = 0;   //!< relative tangential speed along y [m/s]
  //! Gap at t = 0 [m]. 0: the pair touches, so the contact starts on a step (a contact that
  //! starts within a step gets the whole step's tangential displacement at once, LAMMPS's
  //! shear += v_t dt, and its force ratio errs by O(dt / t_c) at the start).
  double gap = 0;
};

//! m* of the case's spheres.
inline double hooke_m_star(const HookeCase& c) {
  const double m1 = mass_of(c.r1), m2 = mass_of(c.r2);
  return m1 * m2 / (m1 + m2);
}

//! The exact answers of the linear spring-dashpot (no limit_damping): duration, restitution.
struct HookeExact {
  double duration, restitution;
};
inline HookeExact hooke_exact(double kn, double gamma_n, double m_star) {
  const double wd = std::sqrt(kn / m_star - 0.25 * gamma_n * gamma_n);
  const double t_c = kPi / wd;
  return {t_c, std::exp(-0.5 * gamma_n * t_c)};
}

//! With limit_damping: the force kn delta + m* gamma_n delta' reaches 0 at omega_d t* = pi -
//! atan2(gamma_n omega_d, omega_0^2 - gamma_n^2 / 2); afterwards the pair flies apart at the
//! rate of that instant, -delta'(t*) / v0 = -exp(-beta t*) (cos - beta/omega_d sin)(omega_d t*).
inline HookeExact hooke_limited(double kn, double gamma_n, double m_star) {
  const double w02 = kn / m_star, beta = 0.5 * gamma_n, wd = std::sqrt(w02 - beta * beta);
  const double theta = kPi - std::atan2(2 * beta * wd, w02 - 2 * beta * beta);
  const double t = theta / wd;
  return {t, -std::exp(-beta * t) * (std::cos(theta) - beta / wd * std::sin(theta))};
}

//! The restitution's first-order error bound at step dt (docs/validation.md): the dashpot
//! switches on with a jump m* gamma_n v0 and, without limit_damping, off with its pull
//! m* gamma_n e v0; velocity Verlet's trapezoidal impulse counts half a step of each, the exact
//! one 0 to 1 step, so |e_sim - e| <= gamma_n dt (1 + e) / 2 (gamma_n dt / 2 with
//! limit_damping: the force is continuous at the end), plus the O((dt / t_c)^2) of the rest.
inline double restitution_bound(const HookeCase& c, double dt, double e) {
  return 0.5 * c.gamma_n * dt * (1 + (c.limit_damping ? 0 : e));
}

struct HookeMeasured : Measured {
  //! The contact point's tangential velocity after the contact over before (along the first
  //! tangent, in the plane of the final normal).
  double tangential_rebound = 0;
  //! The largest |F_t| / |F_n| seen on the first sphere during the contact.
  double max_force_ratio = 0;
};

//! The hooke scene of a collision: one material, no gravity, no walls.
inline scene::Scene hooke_scene(const HookeCase& c, const Numerics& numerics) {
  scene::Material m;
  m.name = "hooke";
  m.density = 2500;
  m.kn = c.kn;
  m.kt = c.kt;
  m.gamma_n = c.gamma_n;
  m.gamma_t = c.gamma_t;
  m.friction_angle_deg = std::atan(c.mu) * 180 / kPi;
  scene::Scene s = empty_scene({m}, {0, 0, 0});
  apply(numerics, s);
  s.simulation.contact_law = scene::ContactLawKind::Hooke;
  s.simulation.limit_damping = c.limit_damping;
  // The numerics' dt fraction is of the Rayleigh time; the hooke step scales with it from its
  // default t_c / 50.
  s.simulation.dt_collision_fraction = scene::Simulation{}.dt_collision_fraction *
                                       numerics.dt_fraction /
                                       scene::Simulation{}.dt_rayleigh_fraction;
  return s;
}

//! Two spheres along x, approaching at v_n, sliding past each other at v_t along y.
template <class Space, class P = DoublePrecision>
HookeMeasured hooke_collision(const HookeCase& c, const Numerics& numerics = {}) {
  scene::Scene s = hooke_scene(c, numerics);
  const double r1 = c.r1, r2 = c.r2;
  const double gap = c.gap;
  const double m1 = mass_of(r1), m2 = mass_of(r2), mt = m1 + m2;
  // Zero total momentum: velocities in the inverse ratio of the masses.
  s.particles = {ball(r1, {-r1 - gap / 2, 0, 0}, {c.v_n * m2 / mt, c.v_t * m2 / mt, 0}, "hooke"),
                 ball(r2, {r2 + gap / 2, 0, 0}, {-c.v_n * m1 / mt, -c.v_t * m1 / mt, 0}, "hooke")};
  Simulation<Space, P> sim(simulation_config(s));
  HookeMeasured out;
  auto v = host_mirror(sim.particles().v);
  auto at = sim.index_of_ids();
  out.momentum_before = m1 * v(at[0], 0) + m2 * v(at[1], 0);
  out.momentum_scale = m1 * std::fabs(v(at[0], 0)) + m2 * std::fabs(v(at[1], 0));
  const double approach = v(at[0], 0) - v(at[1], 0);
  // Without limit_damping the contact ends with the overlap (the dashpot may pull); with it,
  // where the clamped force vanishes.
  time_contact(sim, c.limit_damping, out,
               [&](const auto& x, const auto& f, const std::vector<int>& i) {
                 const double dx = x(i[1], 0) - x(i[0], 0), dy = x(i[1], 1) - x(i[0], 1);
                 const double d = std::sqrt(dx * dx + dy * dy);
                 const double fn = (f(i[0], 0) * dx + f(i[0], 1) * dy) / d; // along n (< 0: push)
                 const double ft = (f(i[0], 1) * dx - f(i[0], 0) * dy) / d;
                 if (fn != 0)
                   out.max_force_ratio = std::max(out.max_force_ratio, std::fabs(ft / fn));
                 return std::pair{d - (r1 + r2), fn};
               });
  v = host_mirror(sim.particles().v);
  auto w = host_mirror(sim.particles().omega);
  auto x = host_mirror(sim.particles().x);
  at = sim.index_of_ids();
  out.momentum_after = m1 * v(at[0], 0) + m2 * v(at[1], 0);
  const int a = at[0], b = at[1];
  // Final normal n (from the first sphere to the second) and tangent t = z x n.
  const double dx = x(b, 0) - x(a, 0), dy = x(b, 1) - x(a, 1), d = std::sqrt(dx * dx + dy * dy);
  const double nx = dx / d, ny = dy / d;
  const double tx = -ny, ty = nx;
  const double dvx = v(a, 0) - v(b, 0), dvy = v(a, 1) - v(b, 1);
  // Contact-point velocity: dv + (r1 w1 + r2 w2) x n; spins are along z here.
  const double wl = r1 * w(a, 2) + r2 * w(b, 2);
  const double ux = dvx - wl * ny, uy = dvy + wl * nx;
  out.restitution = -(dvx * nx + dvy * ny) / approach;
  out.tangential_rebound = c.v_t != 0 ? (ux * tx + uy * ty) / c.v_t : 0;
  return out;
}

} // namespace rolldem::validation
