// The exact-answer cases of `rolldem validate` and `rolldem bench error-vs-time`, measured
// through Simulation on one backend: each builds its scene, applies the numerics under test,
// steps (timed by a Stopwatch: the steps and the per-step reads of the host mirrors, which on host
// backends are the device arrays themselves) and returns what it measured. The references and
// tolerances are in validation_suite.cpp, the physics of each case in docs/validation.md.
#pragma once
#include "collision.hpp"
#include "kernels/simulation.hpp"
#include "kernels/watchdog.hpp"
#include "numerics.hpp"
#include "rolling_sphere.hpp"
#include "scene_builders.hpp"
#include "setup/simulation_config.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace rolldem::validation {

// --- Fig. 1: the rolling sphere's stop -------------------------------------------------------

struct RollingStop {
  double distance = std::numeric_limits<double>::quiet_NaN(); //!< x at the stop [m]
  double time = std::numeric_limits<double>::quiet_NaN();     //!< [s]
};
struct RollingRun {
  std::vector<RollingStop> spheres; //!< one per psi
  double run_seconds = 0;
  long steps = 0;
};

//! The Fig. 1 spheres (one per psi, launched at v0 without spin). The stop is the first step,
//! after the sphere has started rolling (|v - w r| < 1e-4 m/s), with v_x <= 1e-6 m/s. Runs until
//! every sphere stopped or 1.5 times the latest exact stop has passed (NaN: never stopped).
template <class Space, class P = DoublePrecision>
RollingRun rolling_stops(scene::RollingModel model, const std::vector<double>& psis,
                         const Numerics& numerics = {}) {
  scene::Scene s = fig1::fig1_scene(psis, model);
  apply(numerics, s);
  Simulation<Space, P> sim(simulation_config(s));
  const int n = static_cast<int>(psis.size());
  double t_max = 0;
  for (double p : psis)
    t_max = std::max(t_max, 1.5 * fig1::exact(p).t_stop);
  RollingRun out;
  out.spheres.resize(n);
  std::vector<bool> rolled(n, false);
  std::vector<int> index = sim.index_of_ids();
  long layout = sim.layout_version();
  int stopped = 0;
  Stopwatch clock;
  clock.start();
  while (stopped < n && sim.time() < t_max) {
    sim.step();
    if (sim.layout_version() != layout) { // spatial sorting renumbered the spheres
      index = sim.index_of_ids();
      layout = sim.layout_version();
    }
    auto x = host_mirror(sim.particles().x);
    auto v = host_mirror(sim.particles().v);
    auto w = host_mirror(sim.particles().omega);
    for (int k = 0; k < n; ++k) {
      const int i = index[k];
      if (!rolled[k] && std::fabs(v(i, 0) - w(i, 1) * fig1::kR) < 1e-4)
        rolled[k] = true;
      if (rolled[k] && std::isnan(out.spheres[k].time) && v(i, 0) <= 1e-6) {
        out.spheres[k] = {x(i, 0), sim.time()};
        ++stopped;
      }
    }
  }
  clock.stop();
  out.run_seconds = clock.seconds();
  out.steps = sim.steps();
  return out;
}

// --- a sphere on a slope ---------------------------------------------------------------------

struct SlopeRun {
  double acceleration = 0; //!< mean dv_x/dt over the measuring window [m/s^2]
  double drift = 0;        //!< |x_end - x_start| over the window [m]
  double speed = 0;        //!< |v| at the end [m/s]
  double run_seconds = 0;
};

//! The Fig. 1 sphere at rest on a floor inclined by slope_deg, rolling resistance psi: `settle`
//! steps, then a window of `measure` steps over which the mean acceleration and the drift are
//! taken (the window excludes the first elastic transient).
template <class Space, class P = DoublePrecision>
SlopeRun sphere_on_slope(scene::RollingModel model, double psi, double slope_deg, long settle,
                         long measure, const Numerics& numerics = {}) {
  scene::Scene s = fig1::sphere_on_plane(model, psi, slope_deg);
  apply(numerics, s);
  Simulation<Space, P> sim(simulation_config(s));
  Stopwatch clock;
  clock.start();
  for (long k = 0; k < settle; ++k)
    sim.step();
  auto x = host_mirror(sim.particles().x);
  auto v = host_mirror(sim.particles().v);
  const double x1 = x(0, 0), v1 = v(0, 0), t1 = sim.time();
  for (long k = 0; k < measure; ++k)
    sim.step();
  clock.stop();
  x = host_mirror(sim.particles().x);
  v = host_mirror(sim.particles().v);
  SlopeRun out;
  out.acceleration = (v(0, 0) - v1) / (sim.time() - t1);
  out.drift = std::fabs(x(0, 0) - x1);
  out.speed = std::hypot(v(0, 0), v(0, 1), v(0, 2));
  out.run_seconds = clock.seconds();
  return out;
}

// --- rest and energy -------------------------------------------------------------------------

struct RestRun {
  double max_speed = 0; //!< largest |v| over particles and samples [m/s]
  double max_drift = 0; //!< largest |x - x_start| [m]
  double run_seconds = 0;
};

//! Steps `steps` times, sampling every 10th step: the largest speed and displacement since the
//! start (particles in id order).
template <class Space, class P = DoublePrecision>
RestRun watch_rest(Simulation<Space, P>& sim, long steps) {
  std::vector<int> index = sim.index_of_ids(); // by id; -1 for a removed particle
  const int n = static_cast<int>(index.size());
  std::vector<double> start(3 * n);
  {
    auto x = host_mirror(sim.particles().x);
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < 3 && index[k] >= 0; ++d)
        start[3 * k + d] = x(index[k], d);
  }
  long layout = sim.layout_version();
  RestRun out;
  Stopwatch clock;
  clock.start();
  for (long s = 1; s <= steps; ++s) {
    sim.step();
    if (s % 10)
      continue;
    if (sim.layout_version() != layout) {
      index = sim.index_of_ids();
      layout = sim.layout_version();
    }
    auto x = host_mirror(sim.particles().x);
    auto v = host_mirror(sim.particles().v);
    for (int k = 0; k < n; ++k) {
      const int i = index[k];
      if (i < 0)
        continue; // removed (no case removes particles today)
      out.max_speed = std::max(out.max_speed, std::hypot(v(i, 0), v(i, 1), v(i, 2)));
      out.max_drift =
          std::max(out.max_drift, std::hypot(x(i, 0) - start[3 * k], x(i, 1) - start[3 * k + 1],
                                             x(i, 2) - start[3 * k + 2]));
    }
  }
  clock.stop();
  out.run_seconds = clock.seconds();
  return out;
}

//! The Fig. 1 sphere placed at its Hertz equilibrium on a level floor, left for `steps` steps.
template <class Space, class P = DoublePrecision>
RestRun sphere_at_rest(scene::RollingModel model, double psi, long steps,
                       const Numerics& numerics = {}) {
  scene::Scene s = fig1::sphere_on_plane(model, psi, 0);
  apply(numerics, s);
  Simulation<Space, P> sim(simulation_config(s));
  return watch_rest(sim, steps);
}

struct EnergyRun {
  double max_deviation = 0; //!< largest |E - E0| / E0 over the checks
  long steps = 0;
  double run_seconds = 0;
};

//! The elastic frictionless gas of gas_box (e = 1): kinetic + Hertz elastic energy, from the
//! watchdog's scan every kWatchdogEvery steps, against its start.
template <class Space, class P = DoublePrecision>
EnergyRun elastic_gas(long steps, const Numerics& numerics = {}) {
  scene::Scene s = gas_box(1.0, 0, 0, scene::RollingModel::None);
  apply(numerics, s);
  Simulation<Space, P> sim(simulation_config(s));
  Watchdog<Space, P> dog(sim);
  auto energy = [&] {
    dog.check(sim);
    const auto& scan = dog.last_scan();
    return scan.kinetic + scan.elastic + scan.potential;
  };
  const double e0 = energy();
  EnergyRun out;
  Stopwatch clock;
  for (long k = 1; k <= steps; ++k) {
    clock.start();
    sim.step();
    clock.stop();
    if (k % kWatchdogEvery == 0 || k == steps)
      out.max_deviation = std::max(out.max_deviation, std::fabs(energy() - e0) / e0);
  }
  out.steps = steps;
  out.run_seconds = clock.seconds();
  return out;
}

struct PackRun {
  RestRun rest;           //!< over the undamped steps after the settling
  double floor_load = 0;  //!< mean vertical floor load over those steps / total weight
  double kinetic_end = 0; //!< [J] at the end
  int particles = 0;
  double run_seconds = 0; //!< deposit + settle + rest
};

//! The 200-sphere pack of pack_scene (E = 30 MPa, friction and psi 30 deg, `model`), with side
//! walls made frictionless so that they carry no weight: deposited for `deposit` s, settled under
//! background damping 50/s for `settle` s, then `steps` undamped steps watched for creep, then
//! `steps` more over which the floor load is taken: the mean, over every 10th step, of the
//! vertical force the particles exert on the floor.
template <class Space, class P = DoublePrecision>
PackRun settled_pack(scene::RollingModel model, double deposit, double settle, long steps,
                     const Numerics& numerics = {}) {
  scene::Scene s = pack_scene(model, numerics.dt_fraction);
  apply(numerics, s);
  scene::Material smooth = s.materials[0];
  smooth.name = "smooth";
  smooth.friction_angle_deg = 0;
  smooth.rolling_angle_deg = 0;
  smooth.rolling_model = scene::RollingModel::None;
  s.materials.push_back(smooth);
  scene::Interaction side; // sphere against a side wall: normal force only
  side.materials = {"glass", "smooth"};
  side.friction_angle_deg = 0;
  side.rolling_angle_deg = 0;
  side.rolling_model = scene::RollingModel::None;
  s.interactions.push_back(side);
  for (auto& w : s.walls)
    if (w.name != "floor")
      w.material = "smooth";
  Simulation<Space, P> sim(simulation_config(s));
  Stopwatch clock;
  clock.start();
  const long deposit_steps = static_cast<long>(deposit / sim.dt());
  for (long k = 0; k < deposit_steps; ++k)
    sim.step();
  sim.set_damping_rate(50);
  const long settle_steps = static_cast<long>(settle / sim.dt());
  for (long k = 0; k < settle_steps; ++k)
    sim.step();
  sim.set_damping_rate(0);
  clock.stop();
  PackRun out;
  out.rest = watch_rest(sim, steps);
  // The floor load over the same number of steps again, recorded every 10th.
  double weight = 0;
  for (const auto& p : s.particles)
    weight += 2500 * 4.0 / 3.0 * kPi * p.radius * p.radius * p.radius * 9.81;
  double load = 0;
  long samples = 0;
  clock.start();
  for (long k = 1; k <= steps; ++k) {
    const bool record = k % 10 == 0;
    sim.step(record);
    if (record) {
      load += -sim.wall_loads()[0].force.z;
      ++samples;
    }
  }
  clock.stop();
  out.floor_load = load / samples / weight;
  out.kinetic_end = sim.kinetic_energy();
  out.particles = sim.n();
  out.run_seconds = clock.seconds() + out.rest.run_seconds;
  return out;
}

} // namespace rolldem::validation
