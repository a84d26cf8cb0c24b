// Binary collisions through Simulation (force kernel + velocity Verlet at the default step
// dt = 0.2 Rayleigh time): the restitution coefficient set in the scene, the Hertz contact
// duration, exact momentum conservation; and the calibration gamma_n(e) itself.
//
// Tolerances: e within 0.5 % and the duration within 2 % are the resolution of an explicit
// integration with ~25 steps per contact (velocity Verlet, O((dt/T)^2) ~ 0.2 %, and the damping
// seen with the half-step velocity); momentum to 1e-12 relative is rounding: the pair forces are
// equal and opposite bit for bit, so nothing but the additions of the velocity updates can err.
#include "backends.hpp"
#include "kernels/restitution.hpp"
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"
#include "scene_builders.hpp"
#include "setup/simulation_config.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using namespace rolldem;

constexpr double kPi = 3.14159265358979323846;

scene::Material glass(double restitution) {
  return test::glass_material("glass", restitution, 0, 0);
}

double mass_of(double r) {
  return 2500 * 4.0 / 3.0 * kPi * r * r * r;
}
// Same material on both sides: 1/E* = 2 (1 - nu^2) / E.
const double kEStar = 1 / (2 * (1 - 0.25 * 0.25) / 3e9);

scene::Particle ball(double r, scene::Vec3d x, scene::Vec3d v) {
  return test::ball(r, x, v, "glass");
}

scene::Scene empty_scene(double restitution) {
  return test::empty_scene({glass(restitution)});
}

struct Measured {
  double restitution = 0;
  double duration = 0;
  double momentum_before = 0, momentum_after = 0, momentum_scale = 0;
  double dt = 0;
  int steps_in_contact = 0;
};

// Hertz contact duration for gamma_n, relative approach speed v0, m*, R*.
double hertz_duration(double gamma_n, double m_star, double r_star, double v0) {
  const double k = 4.0 / 3.0 * kEStar * std::sqrt(r_star);
  return contact_duration_dimensionless(gamma_n) * std::pow(m_star * m_star / (k * k * v0), 0.2);
}

// Contact start from the gap crossing zero (linear interpolation; before contact the gap is
// linear in t). Contact end: where the (clamped) normal force vanishes, which is what
// contact_duration_dimensionless measures. With damping the force crosses zero with a finite
// slope at positive overlap: extrapolate the last two non-zero force samples. Without damping
// F ~ delta^{3/2} and the end is the gap crossing zero again.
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

template <class Space>
Measured pair_collision(double e, double r1, double r2, double v0, double dt_fraction = 0.2) {
  scene::Scene s = empty_scene(e);
  s.simulation.dt_rayleigh_fraction = dt_fraction;
  const double gap = 1e-5; // ~10 steps of free flight before the contact
  s.particles = {ball(r1, {-r1 - gap / 2, 0, 0}, {v0 / 2, 0, 0}),
                 ball(r2, {r2 + gap / 2, 0, 0}, {-v0 / 2, 0, 0})};
  Simulation<Space> sim(simulation_config(s));
  const double m1 = mass_of(r1), m2 = mass_of(r2);
  Measured out;
  out.dt = sim.dt();
  ContactClock clock{e < 1, sim.dt()};
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  out.momentum_before = m1 * v(0, 0) + m2 * v(1, 0);
  out.momentum_scale = m1 * std::fabs(v(0, 0)) + m2 * std::fabs(v(1, 0));
  const double approach = v(0, 0) - v(1, 0);
  int after = 0;
  for (int k = 0; k < 100000 && after < 5; ++k) {
    sim.step();
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().force);
    const double g = x(1, 0) - x(0, 0) - (r1 + r2);
    clock.sample(sim.time(), g, f(0, 0));
    if (clock.t_end >= 0 && f(0, 0) == 0 && g > 0)
      ++after;
  }
  v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  out.momentum_after = m1 * v(0, 0) + m2 * v(1, 0);
  out.restitution = (v(1, 0) - v(0, 0)) / approach;
  out.duration = clock.t_end - clock.t_start;
  out.steps_in_contact = clock.in_contact;
  return out;
}

template <class Space>
Measured wall_collision(double e, double r, double v0) {
  scene::Scene s = empty_scene(e);
  s.walls = {test::plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass")};
  s.particles = {ball(r, {0, 0, r + 1e-5}, {0, 0, -v0})};
  Simulation<Space> sim(simulation_config(s));
  Measured out;
  out.dt = sim.dt();
  ContactClock clock{e < 1, sim.dt()};
  int after = 0;
  for (int k = 0; k < 100000 && after < 5; ++k) {
    sim.step();
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().force);
    const double g = x(0, 2) - r;
    clock.sample(sim.time(), g, f(0, 2));
    if (clock.t_end >= 0 && f(0, 2) == 0 && g > 0)
      ++after;
  }
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  out.restitution = v(0, 2) / v0;
  out.duration = clock.t_end - clock.t_start;
  out.steps_in_contact = clock.in_contact;
  return out;
}

template <class T>
class Collision : public ::testing::Test {};
TYPED_TEST_SUITE(Collision, rolldem::test::Backends, BackendNames);

} // namespace

TYPED_TEST(Collision, EqualSpheresHeadOnGiveTheRestitutionAndHertzDuration) {
  const double r = 1e-3, v0 = 1.0;
  const double m_star = mass_of(r) / 2, r_star = r / 2;
  for (double e : {0.5, 0.75, 0.9, 1.0}) {
    const Measured m = pair_collision<TypeParam>(e, r, r, v0);
    const double t_hertz = hertz_duration(damping_for_restitution(e), m_star, r_star, v0);
    printf("[ measured ] pair e=%.2f: e_sim=%.6f (rel err %.2e), duration %.4e s vs %.4e s "
           "(rel err %.2e), %d steps in contact\n",
           e, m.restitution, m.restitution / e - 1, m.duration, t_hertz, m.duration / t_hertz - 1,
           m.steps_in_contact);
    EXPECT_NEAR(m.restitution, e, 0.005 * e) << "e = " << e;
    EXPECT_NEAR(m.duration, t_hertz, 0.02 * t_hertz) << "e = " << e;
    EXPECT_GT(m.steps_in_contact, 10); // the test resolves the contact
    if (e == 1.0) {
      // Classical elastic Hertz duration 2.868 (m*^2 / (R* E*^2 v0))^{1/5}.
      const double classical =
          2.868 * std::pow(m_star * m_star / (r_star * kEStar * kEStar * v0), 0.2);
      EXPECT_NEAR(m.duration, classical, 0.02 * classical);
    }
    // Momentum: equal and opposite pair forces.
    EXPECT_LE(std::fabs(m.momentum_after - m.momentum_before), 1e-12 * m.momentum_scale)
        << "e = " << e;
  }
}

TYPED_TEST(Collision, RestitutionDoesNotDependOnImpactSpeed) {
  // The damping law scales as delta^{1/4}: e is the same for every impact speed, and the
  // duration scales as v0^{-1/5}.
  const double r = 1e-3, e = 0.75;
  const double m_star = mass_of(r) / 2, r_star = r / 2;
  for (double v0 : {0.2, 3.0}) {
    const Measured m = pair_collision<TypeParam>(e, r, r, v0);
    const double t_hertz = hertz_duration(damping_for_restitution(e), m_star, r_star, v0);
    printf("[ measured ] pair e=0.75 v0=%.1f: e_sim=%.6f (rel err %.2e), duration rel err %.2e\n",
           v0, m.restitution, m.restitution / e - 1, m.duration / t_hertz - 1);
    EXPECT_NEAR(m.restitution, e, 0.005 * e) << "v0 = " << v0;
    EXPECT_NEAR(m.duration, t_hertz, 0.02 * t_hertz) << "v0 = " << v0;
  }
}

TYPED_TEST(Collision, UnequalSpheresConserveMomentum) {
  const double r1 = 1e-3, r2 = 1.6e-3, v0 = 1.0, e = 0.75;
  const Measured m = pair_collision<TypeParam>(e, r1, r2, v0);
  const double m1 = mass_of(r1), m2 = mass_of(r2);
  const double m_star = m1 * m2 / (m1 + m2), r_star = r1 * r2 / (r1 + r2);
  const double t_hertz = hertz_duration(damping_for_restitution(e), m_star, r_star, v0);
  printf("[ measured ] unequal pair: |dP|/P = %.2e, e rel err %.2e, duration rel err %.2e\n",
         std::fabs(m.momentum_after - m.momentum_before) / m.momentum_scale, m.restitution / e - 1,
         m.duration / t_hertz - 1);
  EXPECT_LE(std::fabs(m.momentum_after - m.momentum_before), 1e-12 * m.momentum_scale);
  EXPECT_NEAR(m.restitution, e, 0.005 * e);
  EXPECT_NEAR(m.duration, t_hertz, 0.02 * t_hertz);
}

TYPED_TEST(Collision, SphereOnAWallGivesTheRestitution) {
  // No gravity, so the rebound speed is the restitution exactly (with gravity g T_c / v0 would
  // bias it by ~0.02 %). Wall: R* = r, m* = m.
  const double r = 2e-3, v0 = 0.8;
  for (double e : {0.5, 0.75, 0.9}) {
    const Measured m = wall_collision<TypeParam>(e, r, v0);
    const double t_hertz = hertz_duration(damping_for_restitution(e), mass_of(r), r, v0);
    printf("[ measured ] wall e=%.2f: e_sim=%.6f (rel err %.2e), duration rel err %.2e\n", e,
           m.restitution, m.restitution / e - 1, m.duration / t_hertz - 1);
    EXPECT_NEAR(m.restitution, e, 0.005 * e) << "e = " << e;
    EXPECT_NEAR(m.duration, t_hertz, 0.02 * t_hertz) << "e = " << e;
  }
}

// At a fine step the collision converges to the calibrated law. The scheme is first order for
// damped contacts (the damping sees the half-step velocity v(t + dt/2) at x(t + dt), and the
// delta^{1/4} damping switches on with infinite slope), so the bound is one step relative to the
// contact duration, dt / T_c (~1.7e-3 here); a wrong calibration or law would not converge.
TYPED_TEST(Collision, ConvergesToTheCalibratedLawAtFineSteps) {
  const double r = 1e-3, v0 = 1.0;
  const double m_star = mass_of(r) / 2, r_star = r / 2;
  for (double e : {0.5, 0.75, 0.9}) {
    const Measured m = pair_collision<TypeParam>(e, r, r, v0, 0.2 / 32);
    const double t_hertz = hertz_duration(damping_for_restitution(e), m_star, r_star, v0);
    const double bound = m.dt / t_hertz;
    printf("[ measured ] pair e=%.2f dt=t_R/160: e rel err %.2e, duration rel err %.2e "
           "(bound dt/T_c = %.2e)\n",
           e, m.restitution / e - 1, m.duration / t_hertz - 1, bound);
    EXPECT_NEAR(m.restitution, e, bound * e) << "e = " << e;
    EXPECT_NEAR(m.duration, t_hertz, bound * t_hertz) << "e = " << e;
    EXPECT_LE(std::fabs(m.momentum_after - m.momentum_before), 1e-12 * m.momentum_scale);
  }
}

// Host-only: the calibration of gamma_n.
TEST(RestitutionCalibration, RoundTripAndLimits) {
  double previous = -1;
  for (double e : {0.99, 0.9, 0.75, 0.5, 0.3, 0.1}) {
    const double g = damping_for_restitution(e);
    EXPECT_GT(g, previous) << "gamma_n must grow as e falls";
    previous = g;
    // Bisection to 1e-10 in gamma_n; e(gamma) has slope O(1).
    EXPECT_NEAR(restitution_for_damping(g), e, 1e-8) << "e = " << e;
  }
  EXPECT_EQ(damping_for_restitution(1.0), 0.0);
  // Undamped Hertz: RK4 conserves the energy to ~1e-9, so e = 1.
  EXPECT_NEAR(restitution_for_damping(0.0), 1.0, 1e-8);
  // The dimensionless elastic duration, mapped to the classical form: tau(0) (9/16)^{1/5}
  // = 2.868 (given to 4 digits).
  EXPECT_NEAR(contact_duration_dimensionless(0.0) * std::pow(9.0 / 16.0, 0.2), 2.868, 1e-3);
  // A strongly damped contact still ends (finite, positive duration).
  const double t01 = contact_duration_dimensionless(damping_for_restitution(0.1));
  EXPECT_GT(t01, 0.0);
  EXPECT_TRUE(std::isfinite(t01));
  for (double bad : {0.0, -0.1, 1.1, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(damping_for_restitution(bad), std::invalid_argument) << bad;
}
