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
#include "setup/simulation_config.hpp"
#include "validate/collision.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation;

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
    const Measured m = pair_collision<TypeParam>(e, r, r, v0, Numerics{0.2 / 32});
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
