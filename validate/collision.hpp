// Binary collisions measured through Simulation: two spheres head on, or one on a plane wall,
// without gravity. The contact's duration (from the gap crossing zero to the normal force
// vanishing) and the restitution (separation over approach speed), with the Hertz duration the
// damped law gives (kernels/restitution.hpp). Used by tests/test_collision.cpp and by
// `rolldem validate` / `rolldem bench error-vs-time` (validate/validation_suite.cpp).
#pragma once
#include "kernels/restitution.hpp"
#include "kernels/simulation.hpp"
#include "numerics.hpp"
#include "scene/scene.hpp"
#include "scene_builders.hpp"
#include "setup/simulation_config.hpp"

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace rolldem::validation {

inline constexpr double kPi = 3.14159265358979323846;

//! The host copy of a View (the View itself on host backends).
template <class View>
auto host_mirror(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

//! Mass of a glass sphere of radius r (2500 kg/m^3).
inline double mass_of(double r) {
  return 2500 * 4.0 / 3.0 * kPi * r * r * r;
}
//! Same material on both sides: 1/E* = 2 (1 - nu^2) / E.
inline const double kEStar = 1 / (2 * (1 - 0.25 * 0.25) / 3e9);

struct Measured {
  double restitution = 0;
  double duration = 0;
  double momentum_before = 0, momentum_after = 0, momentum_scale = 0;
  double dt = 0;
  int steps_in_contact = 0;
  double run_seconds = 0; //!< stepping wall time
};

//! Hertz contact duration for gamma_n, relative approach speed v0, m*, R*.
inline double hertz_duration(double gamma_n, double m_star, double r_star, double v0) {
  const double k = 4.0 / 3.0 * kEStar * std::sqrt(r_star);
  return contact_duration_dimensionless(gamma_n) * std::pow(m_star * m_star / (k * k * v0), 0.2);
}

// Contact start from the gap crossing zero (linear interpolation; before contact the gap is
// linear in t). Contact end: where the (clamped) normal force vanishes, which is what
// contact_duration_dimensionless measures. With damping the force crosses zero with a finite
// slope at positive overlap: extrapolate the last two non-zero force samples. Without damping
// F ~ delta^{3/2} and the end is the gap crossing zero again.
//! Start and end of one contact from per-step samples of the gap and the normal force.
struct ContactClock {
  bool damped;
  double dt;
  double prev_gap = std::numeric_limits<double>::quiet_NaN(), prev_f = 0, prev_t = 0;
  double prev_f_2 = 0; // the force sample before prev_f
  double t_start = -1, t_end = -1;
  int in_contact = 0;
  void sample(double t, double gap, double f) {
    f = std::fabs(f);
    if (t_start < 0 && gap < 0 && prev_gap >= 0)
      t_start = prev_t + (t - prev_t) * prev_gap / (prev_gap - gap);
    if (t_start >= 0 && t_end < 0) {
      if (f > 0)
        ++in_contact;
      if (damped && f == 0 && prev_f > 0 && in_contact >= 2)
        t_end = prev_t + dt * prev_f / (prev_f_2 - prev_f);
      if (!damped && gap >= 0 && prev_gap < 0)
        t_end = prev_t + (t - prev_t) * (-prev_gap) / (gap - prev_gap);
    }
    prev_f_2 = prev_f;
    prev_f = f;
    prev_gap = gap;
    prev_t = t;
  }
};

//! The glass scene of a collision: no gravity, no walls, no particles yet.
inline scene::Scene collision_scene(double e, const Numerics& numerics) {
  scene::Scene s = empty_scene({glass_material("glass", e, 0, 0)}, {0, 0, 0});
  apply(numerics, s);
  return s;
}

//! Steps until the contact has ended and 5 more steps have passed apart, sampling every step
//! `sample(x, f, at)` -> {gap, normal force on the first body}, where at[id] is the particle's
//! current index (spatial sorting may renumber). Fills the clock's fields of `out`.
template <class Space, class P, class Sample>
void time_contact(Simulation<Space, P>& sim, bool damped, Measured& out, Sample sample) {
  out.dt = sim.dt();
  ContactClock clock{damped, sim.dt()};
  int after = 0;
  std::vector<int> at = sim.index_of_ids();
  long layout = sim.layout_version();
  // The state before the first step: a contact that starts at t = 0 (a pair placed touching)
  // is timed from there.
  {
    const auto [gap, force] =
        sample(host_mirror(sim.particles().x), host_mirror(sim.particles().force), at);
    clock.sample(sim.time(), gap, 0 * force);
  }
  Stopwatch stopwatch;
  stopwatch.start();
  for (int k = 0; k < 100000 && after < 5; ++k) {
    sim.step();
    if (sim.layout_version() != layout) {
      at = sim.index_of_ids();
      layout = sim.layout_version();
    }
    const auto [gap, force] =
        sample(host_mirror(sim.particles().x), host_mirror(sim.particles().force), at);
    clock.sample(sim.time(), gap, force);
    if (clock.t_end >= 0 && force == 0 && gap > 0)
      ++after;
  }
  stopwatch.stop();
  out.run_seconds = stopwatch.seconds();
  out.duration = clock.t_end - clock.t_start;
  out.steps_in_contact = clock.in_contact;
}

//! Two spheres head on at relative speed v0, along x.
template <class Space, class P = DoublePrecision>
Measured pair_collision(double e, double r1, double r2, double v0, const Numerics& numerics = {}) {
  scene::Scene s = collision_scene(e, numerics);
  const double gap = 1e-5; // ~10 steps of free flight before the contact
  s.particles = {ball(r1, {-r1 - gap / 2, 0, 0}, {v0 / 2, 0, 0}, "glass"),
                 ball(r2, {r2 + gap / 2, 0, 0}, {-v0 / 2, 0, 0}, "glass")};
  Simulation<Space, P> sim(simulation_config(s));
  const double m1 = mass_of(r1), m2 = mass_of(r2);
  Measured out;
  auto v = host_mirror(sim.particles().v);
  auto at = sim.index_of_ids();
  out.momentum_before = m1 * v(at[0], 0) + m2 * v(at[1], 0);
  out.momentum_scale = m1 * std::fabs(v(at[0], 0)) + m2 * std::fabs(v(at[1], 0));
  const double approach = v(at[0], 0) - v(at[1], 0);
  time_contact(sim, e < 1, out, [&](const auto& x, const auto& f, const std::vector<int>& i) {
    return std::pair{x(i[1], 0) - x(i[0], 0) - (r1 + r2), f(i[0], 0)};
  });
  v = host_mirror(sim.particles().v);
  at = sim.index_of_ids();
  out.momentum_after = m1 * v(at[0], 0) + m2 * v(at[1], 0);
  out.restitution = (v(at[1], 0) - v(at[0], 0)) / approach;
  return out;
}

//! One sphere onto a plane wall at speed v0.
template <class Space, class P = DoublePrecision>
Measured wall_collision(double e, double r, double v0, const Numerics& numerics = {}) {
  scene::Scene s = collision_scene(e, numerics);
  s.walls = {plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass")};
  s.particles = {ball(r, {0, 0, r + 1e-5}, {0, 0, -v0}, "glass")};
  Simulation<Space, P> sim(simulation_config(s));
  Measured out;
  time_contact(sim, e < 1, out, [&](const auto& x, const auto& f, const std::vector<int>&) {
    return std::pair{x(0, 2) - r, f(0, 2)}; // one particle: index 0
  });
  out.restitution = host_mirror(sim.particles().v)(0, 2) / v0;
  return out;
}

} // namespace rolldem::validation
