// Velocity Verlet through Simulation: a sphere (r = 1 cm) resting on a floor under gravity,
// started at the equilibrium overlap with an upward velocity, oscillates in the undamped Hertz
// well without ever leaving the floor (energy = 25 % of what it would need to lift off). No
// friction, no damping: a smooth conservative problem, where the scheme must be second order and
// symplectic (bounded energy error, no drift).
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"
#include "setup/simulation_config.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace {

using namespace rolldem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kR = 0.01, kRho = 2500, kE = 3e9, kNu = 0.25, kG = 9.81;
const double kMass = kRho * 4.0 / 3.0 * kPi * kR * kR * kR;
// Sphere on a wall of the same material: 1/E* = 2 (1 - nu^2)/E, R* = r.
const double kK = 4.0 / 3.0 * (1 / (2 * (1 - kNu * kNu) / kE)) * std::sqrt(kR);
const double kDeltaEq = std::pow(kMass * kG / kK, 2.0 / 3.0); // K delta^{3/2} = m g
// Lift-off needs U(0) - U(delta_eq) = 0.6 m g delta_eq; start with a quarter of it.
const double kV0 = std::sqrt(0.25 * 2 * 0.6 * kG * kDeltaEq);
// Small-amplitude angular frequency at the equilibrium: k = 3/2 K sqrt(delta_eq).
const double kOmega0 = std::sqrt(1.5 * kK * std::sqrt(kDeltaEq) / kMass);

scene::Scene resting_sphere(std::optional<double> dt) {
  scene::Scene s;
  s.source = "test";
  s.name = "oscillator";
  s.simulation.gravity = {0, 0, -kG};
  s.simulation.dt = dt;
  scene::Material m;
  m.name = "m";
  m.density = kRho;
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  m.restitution = 1;
  s.materials = {m};
  scene::Wall w;
  w.name = "floor";
  w.material = "m";
  s.walls = {w};
  scene::Particle p;
  p.radius = kR;
  p.position = {0, 0, kR - kDeltaEq};
  p.velocity = {0, 0, kV0};
  p.material = "m";
  s.particles = {p};
  return s;
}

// Total mechanical energy: kinetic + gravity + Hertz elastic (2/5 K delta^{5/2}).
template <class Space>
double energy(const Simulation<Space>& sim, double* delta_out = nullptr) {
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  const double delta = kR - x(0, 2);
  if (delta_out)
    *delta_out = delta;
  const double ke = 0.5 * kMass * (v(0, 0) * v(0, 0) + v(0, 1) * v(0, 1) + v(0, 2) * v(0, 2));
  const double elastic = delta > 0 ? 0.4 * kK * std::pow(delta, 2.5) : 0.0;
  return ke + kMass * kG * x(0, 2) + elastic;
}

template <class Space>
double z_after(int steps, double t_end) {
  Simulation<Space> sim(simulation_config(resting_sphere(t_end / steps)));
  for (int k = 0; k < steps; ++k)
    sim.step();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  return x(0, 2);
}

template <class T>
class Integrator : public ::testing::Test {};
TYPED_TEST_SUITE(Integrator, rolldem::test::Backends, BackendNames);

} // namespace

TYPED_TEST(Integrator, SecondOrderInTheTimeStep) {
  // Three periods; 40, 80, 160 steps per period against a reference with 1280 per period, whose
  // own error (1/64 of the finest run's) moves the ratios by < 2 %.
  const double t_end = 3 * 2 * kPi / kOmega0;
  const int n0 = 120;
  const double z_ref = z_after<TypeParam>(32 * n0, t_end);
  double err[3];
  for (int k = 0; k < 3; ++k)
    err[k] = std::fabs(z_after<TypeParam>(n0 << k, t_end) - z_ref);
  const double r1 = err[0] / err[1], r2 = err[1] / err[2];
  printf("[ measured ] |z - z_ref| = %.3e, %.3e, %.3e m (amplitude %.2e m); ratios %.3f %.3f\n",
         err[0], err[1], err[2], kV0 / kOmega0, r1, r2);
  // Errors must be far above rounding (z ~ 1e-2 m, ulp ~ 2e-18 m) for the ratio to mean anything.
  ASSERT_GT(err[2], 1e-14);
  EXPECT_GE(r1, 3.5);
  EXPECT_LE(r1, 4.5);
  EXPECT_GE(r2, 3.5);
  EXPECT_LE(r2, 4.5);
}

TYPED_TEST(Integrator, EnergyOfTheUndampedOscillationIsBounded) {
  // Velocity Verlet on x'' = -w^2 x conserves v^2 + w^2 x^2 (1 - (w dt)^2 / 4) exactly, so the
  // true energy oscillates within (w dt)^2 / 4 of the oscillation energy E_osc, with no drift.
  // The Hertz well is stiffer at larger overlap: use w at the largest overlap reached, and a
  // factor 2 for the anharmonic terms. Over 50 periods the energy must stay inside that band,
  // and the mean over the last 10 periods must equal the mean over the first 10 to 10 % of it.
  Simulation<TypeParam> sim(simulation_config(resting_sphere(std::nullopt)));
  const double dt = sim.dt(); // default: 0.2 Rayleigh time
  const double period = 2 * kPi / kOmega0;
  const int per_period = static_cast<int>(period / dt);
  const int n_periods = 50, steps = n_periods * per_period;
  double delta = 0;
  const double e0 = energy(sim, &delta);
  const double u_eq = kMass * kG * (kR - kDeltaEq) + 0.4 * kK * std::pow(kDeltaEq, 2.5);
  const double e_osc = e0 - u_eq;
  double max_dev = 0, min_delta = delta, max_delta = delta, first = 0, last = 0;
  const int window = 10 * per_period;
  for (int k = 1; k <= steps; ++k) {
    sim.step();
    const double e = energy(sim, &delta);
    max_dev = std::max(max_dev, std::fabs(e - e0));
    min_delta = std::min(min_delta, delta);
    max_delta = std::max(max_delta, delta);
    if (k <= window)
      first += e / window;
    if (k > steps - window)
      last += e / window;
  }
  const double w_max = std::sqrt(1.5 * kK * std::sqrt(max_delta) / kMass);
  const double bound = 2 * (w_max * dt) * (w_max * dt) / 4 * e_osc;
  printf("[ measured ] %d steps/period, overlap %.3e..%.3e m: max |E - E0| = %.3e J = %.3f of the "
         "bound %.3e J (E_osc %.3e J); drift of the 10-period mean %.3e J\n",
         per_period, min_delta, max_delta, max_dev, max_dev / bound, bound, e_osc,
         std::fabs(last - first));
  ASSERT_GT(min_delta, 0) << "the sphere must stay in contact";
  EXPECT_LE(max_dev, bound);
  EXPECT_LE(std::fabs(last - first), 0.1 * bound);
  // Both checks must be meaningful: E_osc is far above the rounding of E (~1e-19 J).
  EXPECT_GT(e_osc, 1e-12);
}

TYPED_TEST(Integrator, EnergyErrorScalesWithTheSquareOfTheStep) {
  // The band above is O(dt^2): halving dt must shrink the largest deviation ~4x (3..5 allows
  // for where the samples fall within the oscillation).
  const double period = 2 * kPi / kOmega0;
  double dev[2];
  for (int k = 0; k < 2; ++k) {
    const int n = 40 << k; // steps per period
    Simulation<TypeParam> sim(simulation_config(resting_sphere(period / n)));
    const double e0 = energy(sim);
    dev[k] = 0;
    for (int s = 0; s < 10 * n; ++s) {
      sim.step();
      dev[k] = std::max(dev[k], std::fabs(energy(sim) - e0));
    }
  }
  printf("[ measured ] max energy deviation at 40 and 80 steps/period: %.3e, %.3e J (ratio %.3f)\n",
         dev[0], dev[1], dev[0] / dev[1]);
  EXPECT_GE(dev[0] / dev[1], 3.0);
  EXPECT_LE(dev[0] / dev[1], 5.0);
}
