// The run-time watchdog (kernels/watchdog.hpp) guard by guard, on every backend: a non-finite
// value, an overlap beyond max_overlap_fraction (particle pair and wall), a particle outside the
// domain (given and automatic), and what a failure reports: the particle by its input id (also
// after the spatial sort renumbered it), the quantity, the step and time, and the last good
// state. The energy rule is exercised by test_stability (unstable steps, moving walls).
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "kernels/watchdog.hpp"
#include "setup/simulation_config.hpp"
#include "setup/state_pack.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace rolldem;

template <class T>
class WatchdogTest : public ::testing::Test {};
TYPED_TEST_SUITE(WatchdogTest, rolldem::test::Backends, BackendNames);

// A row of n unit spheres (r = 1 mm) along x, in reverse order of id (so that the spatial sort
// renumbers them), 3 mm apart, at rest, no gravity.
scene::Scene row(int n) {
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", 0.75, 30, 0)});
  for (int k = 0; k < n; ++k) {
    s.particles.push_back(validation::ball(1e-3, {-3e-3 * k, 0, 0}, {0, 0, 0}, "glass"));
    s.particles.back().name = "p" + std::to_string(k);
  }
  s.simulation.duration = 1;
  return s;
}

// Sets component d of particle `id`'s velocity (by id, whatever its current index).
template <class Space>
void poke_velocity(const Simulation<Space>& sim, int id, int d, double value) {
  auto v = sim.particles().v; // a View handle: writes reach the simulation's data
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  h(sim.index_of_ids().at(id), d) = value;
  Kokkos::deep_copy(v, h);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

} // namespace

TYPED_TEST(WatchdogTest, NonFiniteValueNamesTheParticleByIdAfterSorting) {
  Simulation<TypeParam> sim(simulation_config(row(20)));
  sim.set_sort_interval(1);
  Watchdog<TypeParam> dog(sim);
  for (int k = 0; k < 3; ++k)
    sim.step(false);
  ASSERT_FALSE(dog.check(sim)) << "a row at rest passes";
  ASSERT_GE(sim.sorts(), 1);
  ASSERT_NE(sim.index_of_ids()[13], 13) << "the sort must have renumbered the row for this test";
  poke_velocity(sim, 13, 1, std::nan(""));
  const auto f = dog.check(sim);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->guard, "non-finite");
  EXPECT_EQ(f->quantity, "velocity vy");
  EXPECT_EQ(f->particle.id, 13);
  EXPECT_EQ(f->particle.name, "p13");
  EXPECT_EQ(f->step, 3);
  EXPECT_TRUE(contains(f->message, "step 3, t = ")) << f->message;
  EXPECT_TRUE(contains(f->message, "particle 13 \"p13\" velocity vy = nan is not a finite number"))
      << f->message;
  EXPECT_TRUE(contains(f->message, "Likely cause: ")) << f->message;
  // dt is the default 0.2 Rayleigh times: not blamed.
  EXPECT_FALSE(contains(f->message, "use dt = \"auto\"")) << f->message;
}

// The kept state is the last one that passed, in id order, and finite.
TYPED_TEST(WatchdogTest, FailureStateIsTheLastGoodCheck) {
  scene::Scene s = row(8);
  for (auto& p : s.particles)
    p.velocity = {0.1, 0, 0};
  Simulation<TypeParam> sim(simulation_config(s));
  sim.set_sort_interval(1);
  Watchdog<TypeParam> dog(sim);
  for (int k = 0; k < 50; ++k)
    sim.step(false);
  ASSERT_FALSE(dog.check(sim));
  const auto good = scene_particles(sim.snapshot(), s);
  const double t_good = sim.time();
  for (int k = 0; k < 30; ++k)
    sim.step(false);
  poke_velocity(sim, 5, 0, HUGE_VAL);
  ASSERT_TRUE(dog.check(sim));
  EXPECT_EQ(dog.good_step(), 50);
  const scene::Pack pack = failure_pack(dog.failure_state(), s);
  EXPECT_EQ(pack.time, t_good);
  ASSERT_EQ(pack.particles.size(), good.size());
  for (size_t k = 0; k < good.size(); ++k) {
    EXPECT_EQ(pack.particles[k].name, good[k].name);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(pack.particles[k].position[d], good[k].position[d]) << k;
      EXPECT_EQ(pack.particles[k].velocity[d], good[k].velocity[d]) << k;
    }
  }
}

// Two spheres 0.3 r into each other: stopped at max_overlap_fraction 0.1 (the default), passed at
// 0.5; the scan's elastic energy is the Hertz 2/5 k delta^(5/2) of the one pair (counted once in
// the half list).
TYPED_TEST(WatchdogTest, OverlapOfAPairBeyondTheLimit) {
  const double r = 1e-3, delta = 0.3 * r;
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", 0.75, 30, 0)});
  s.particles = {validation::ball(r, {0, 0, 0}, {0, 0, 0}, "glass"),
                 validation::ball(r, {2 * r - delta, 0, 0}, {-0.5, 0, 0}, "glass")};
  s.simulation.duration = 1;
  {
    Simulation<TypeParam> sim(simulation_config(s));
    sim.step(false); // builds the neighbour list the scan walks
    Watchdog<TypeParam> dog(sim);
    const auto f = dog.check(sim);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->guard, "overlap");
    EXPECT_EQ(f->particle.id, 0);
    EXPECT_NEAR(f->value, dog.last_scan().overlap_depth / r, 1e-12);
    EXPECT_NEAR(f->value, 0.3, 0.05); // after one step of the Hertz repulsion
    EXPECT_TRUE(contains(f->message, "overlaps particle 1 by ")) << f->message;
    EXPECT_TRUE(contains(f->message, "more than simulation.max_overlap_fraction = 0.1"))
        << f->message;
  }
  s.simulation.max_overlap_fraction = 0.5;
  Simulation<TypeParam> sim(simulation_config(s));
  Watchdog<TypeParam> dog(sim);
  sim.step(false);
  ASSERT_FALSE(dog.check(sim));
  const WatchScan& scan = dog.last_scan();
  const double d = scan.overlap_depth, e_star = 1 / (2 * (1 - 0.25 * 0.25) / 3e9);
  const double elastic = 0.4 * 4.0 / 3.0 * e_star * std::sqrt(r / 2) * std::pow(d, 2.5);
  EXPECT_NEAR(scan.elastic, elastic, 1e-9 * elastic);
  EXPECT_NEAR(scan.overlap, d / r, 1e-15);
  // Momentum: v0 + v1 = -0.5 m/s, so the approach speed v0 - v1 is 0.5 + 2 v0.
  EXPECT_NEAR(scan.overlap_speed, 0.5 + 2 * sim.snapshot()[0].velocity[0], 1e-9);
}

TYPED_TEST(WatchdogTest, OverlapWithAWallNamesTheWall) {
  const double r = 1e-3;
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", 0.75, 30, 0)});
  s.walls = {validation::plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass")};
  s.particles = {validation::ball(r, {0, 0, 0.8 * r}, {0, 0, 0}, "glass")};
  s.particles[0].name = "ball";
  s.simulation.duration = 1;
  Simulation<TypeParam> sim(simulation_config(s));
  Watchdog<TypeParam> dog(sim);
  const auto f = dog.check(sim);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->guard, "overlap");
  EXPECT_NEAR(f->value, 0.2, 1e-12);
  EXPECT_TRUE(contains(f->message,
                       "particle 0 \"ball\" overlaps wall 0 \"floor\" by 0.0002 m = 0.2 "
                       "of the smaller radius"))
      << f->message;
}

// A sphere at 1 m/s leaves the domain box [-5, 5] mm: stopped at the first check after it
// crossed (checks every kWatchdogEvery steps), not before.
TYPED_TEST(WatchdogTest, ParticleLeavingTheDomain) {
  scene::Scene s = row(3);
  s.particles[2].velocity = {0, 0, 1};
  s.simulation.domain_min = scene::Vec3d{-10e-3, -5e-3, -5e-3};
  s.simulation.domain_max = scene::Vec3d{5e-3, 5e-3, 5e-3};
  Simulation<TypeParam> sim(simulation_config(s));
  Watchdog<TypeParam> dog(sim);
  std::optional<WatchdogFailure> f;
  while (!f && sim.time() < 0.01) {
    sim.step(false);
    if (sim.steps() % kWatchdogEvery == 0)
      f = dog.check(sim);
  }
  ASSERT_TRUE(f);
  const double crossed = 5e-3 / 1.0; // free flight at 1 m/s
  EXPECT_EQ(f->guard, "domain");
  EXPECT_EQ(f->particle.id, 2);
  EXPECT_GE(f->time, crossed - 1e-12);
  EXPECT_LT(f->time, crossed + kWatchdogEvery * sim.dt() + 1e-12);
  EXPECT_NEAR(f->value, f->particle.x.z - 5e-3, 1e-15);
  EXPECT_TRUE(contains(f->message, "outside the domain")) << f->message;
}

// Without domain_min/max: the particles' and walls' bounding box, grown on every side by its
// longest edge plus v T + |g| T^2 / 2 (the farthest anything can fly in the run).
TEST(WatchdogSettings, AutomaticDomain) {
  scene::Scene s =
      validation::empty_scene({validation::glass_material("glass", 0.75, 30, 0)}, {0, 0, -10});
  s.particles = {validation::ball(1e-3, {0, 0, 0}, {3, 0, 4}, "glass"),
                 validation::ball(1e-3, {0.01, 0, 0}, {0, 0, 0}, "glass")};
  s.walls = {validation::plane_wall("floor", {0, 0, -0.02}, {0, 0, 1}, "glass")};
  s.simulation.duration = 0.1;
  const WatchdogSettings w = watchdog_settings(s);
  const double edge = 0.02 + 1e-3, margin = edge + 5 * 0.1 + 0.5 * 10 * 0.01;
  EXPECT_NEAR(w.domain_lo.x, -1e-3 - margin, 1e-15);
  EXPECT_NEAR(w.domain_hi.x, 0.011 + margin, 1e-15);
  EXPECT_NEAR(w.domain_lo.z, -0.02 - margin, 1e-15);
  EXPECT_NEAR(w.domain_hi.z, 1e-3 + margin, 1e-15);
  EXPECT_EQ(w.max_overlap_fraction, 0.1);
}

// dt well above the Rayleigh time: the message blames it, with the ratio and the fix.
TEST(WatchdogMessage, BlamesALargeTimeStep) {
  WatchScan scan;
  scan.nonfinite = 4;
  scan.nonfinite_quantity = kWatchForce;
  scan.nonfinite_component = 2;
  scan.nonfinite_value = HUGE_VAL;
  WatchContext ctx;
  ctx.step = 1200;
  ctx.time = 0.0123;
  ctx.dt = 4.1e-6;
  ctx.rayleigh_time = 3.7e-6;
  ctx.stage = "push";
  const WatchdogSettings settings;
  const WatchVerdict v = judge(scan, nullptr, ctx, settings, 0);
  ASSERT_EQ(v.guard, "non-finite");
  WatchOffender who;
  who.index = 4;
  who.id = 9;
  const WatchdogFailure f = describe(v, scan, nullptr, ctx, settings, who, {}, {});
  EXPECT_EQ(
      f.message,
      "watchdog stopped the run at step 1200, t = 0.0123 s (stage \"push\"): particle 9 force fz "
      "= inf is not a finite number. Likely cause: dt = 4.1e-06 s is 1.1x the Rayleigh time "
      "3.7e-06 s of the smallest particle (at this stage's moduli), and packs go unstable from "
      "about 1.5x it (docs/results.md); use dt = \"auto\" (dt_fraction 0.2).");
}
