// The mixed and float precisions (kernels/precision.hpp): the contact law in float agrees with
// the double law to float rounding; whole simulations in mixed and float keep the physics the
// double tests check (restitution, Hertz duration, the Fig. 1 stop) within tolerances stated
// here; backends agree bit for bit in every precision; a checkpoint continues bit for bit in its
// own precision and is refused by another.
//
// Tolerances. The float law: 1e-5 relative on forces and moments (float's epsilon is 6e-8; the
// law has ~40 operations, the square roots of small overlaps among them). Collisions: the double
// tests' 0.5 % (restitution) and 2 % (duration), which both precisions meet (measured 2026-12-17:
// 5.5e-4 and 2.6e-3 in each). Fig. 1: the rigid-body stop within 1e-3 (measured: at most 3.0e-4;
// double's is 2.8e-4). What each precision measured is printed.
#include "backends.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/restitution.hpp"
#include "kernels/simulation.hpp"
#include "setup/simulation_config.hpp"
#include "validate/cases.hpp"
#include "validate/collision.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation;

template <class T>
class PrecisionRuns : public ::testing::Test {};
TYPED_TEST_SUITE(PrecisionRuns, rolldem::test::Backends, BackendNames);

template <class T>
ContactKinematicsT<T> kinematics_as(const ContactKinematics& c) {
  ContactKinematicsT<T> o;
  o.n = vec_cast<T>(c.n);
  o.delta = static_cast<T>(c.delta);
  o.lever = static_cast<T>(c.lever);
  o.r_eff = static_cast<T>(c.r_eff);
  o.m_eff = static_cast<T>(c.m_eff);
  o.inertia_eff = static_cast<T>(c.inertia_eff);
  o.inertia_roll = static_cast<T>(c.inertia_roll);
  o.dv = vec_cast<T>(c.dv);
  o.w_lever = vec_cast<T>(c.w_lever);
  o.dv_pred = vec_cast<T>(c.dv_pred);
  o.w_lever_pred = vec_cast<T>(c.w_lever_pred);
  o.w_rel = vec_cast<T>(c.w_rel);
  return o;
}

double relative_difference(Vec3 a, Vec3T<float> b, double scale) {
  return norm(a - vec_cast<double>(b)) / scale;
}

// A random glass contact (r 0.75-1.25 mm, overlap 1e-4 - 1e-2 of r, speeds up to 0.5 m/s).
ContactKinematics random_contact(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  ContactKinematics c{};
  Vec3 n{u(rng), u(rng), u(rng)};
  c.n = (1 / norm(n)) * n;
  const double r = 1e-3 * (1 + 0.25 * u(rng)), m = 2500 * 4.0 / 3 * M_PI * r * r * r;
  c.delta = r * std::pow(10.0, -4 + 2 * pos(rng));
  c.lever = r;
  c.r_eff = r / 2;
  c.m_eff = m / 2;
  c.inertia_eff = 0.4 * m * r * r / 2;
  c.inertia_roll = 3.5 * c.inertia_eff;
  c.dv = 0.5 * Vec3{u(rng), u(rng), u(rng)};
  c.w_lever = (0.5 / r * r) * Vec3{u(rng), u(rng), u(rng)};
  c.dv_pred = c.dv;
  c.w_lever_pred = c.w_lever;
  c.w_rel = (100.0) * Vec3{u(rng), u(rng), u(rng)};
  return c;
}

// One law (friction, damping, `Rolling`) in double and in float from the same inputs, histories
// carried over 20 steps: forces and moments agree to float rounding.
template <RollingModels Rolling>
void expect_float_law_matches(RollingModel model) {
  std::mt19937_64 rng(7);
  PairParams p;
  p.e_star = 0.5 * 6.3e10 / (1 - 0.2 * 0.2);
  p.g_star = p.e_star / 2.2;
  p.gamma_n = 0.2;
  p.sqrt_st_over_sn = std::sqrt(4 * p.g_star / p.e_star);
  p.mu = std::tan(30 * M_PI / 180);
  p.mu_r = std::tan(15 * M_PI / 180);
  p.rolling_damping = 0.3;
  p.rolling = model;
  const PairParamsT<float> pf = p.as<float>();
  const double dt = 2e-7;
  const StepConstants kd = StepConstants::of(dt, dt);
  const StepConstantsT<float> kf = StepConstantsT<float>::of(dt, dt);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const ContactKinematics c = random_contact(rng);
    const ContactKinematicsT<float> cf = kinematics_as<float>(c);
    Vec3 shear{0, 0, 0}, spring{0, 0, 0};
    Vec3T<float> shear_f{0, 0, 0}, spring_f{0, 0, 0};
    for (int step = 0; step < 20; ++step) {
      const ContactResult rd = contact_force<true, true, Rolling>(p, c, kd, shear, spring);
      const ContactResultT<float> rf =
          contact_force<true, true, Rolling>(pf, cf, kf, shear_f, spring_f);
      const double f_scale = std::max(rd.fn, 1e-30);
      const double m_scale = std::max(p.mu_r * c.r_eff * rd.fn, 1e-30);
      worst = std::max(worst, relative_difference(rd.force, rf.force, f_scale));
      worst = std::max(worst, relative_difference(rd.n_cross_ft, rf.n_cross_ft, f_scale));
      if constexpr (Rolling != kNoRolling)
        worst = std::max(worst, relative_difference(rd.rolling, rf.rolling, m_scale));
    }
  }
  printf("[ measured ] float law vs double law, worst relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-5);
}

template <class Space, class P>
void advance(Simulation<Space, P>& sim, int steps) {
  for (int k = 0; k < steps; ++k)
    sim.step((sim.steps() + 1) % 25 == 0);
}

template <class Space, class P>
std::vector<double> positions(const Simulation<Space, P>& sim) {
  std::vector<double> out;
  for (const auto& q : sim.snapshot())
    out.insert(out.end(), q.position.begin(), q.position.end());
  return out;
}

// The falling box with a wall pushed inward: sliding, both rolling models, wall springs, moving
// walls and neighbour rebuilds are all in play. (Unused in a double-only build.)
[[maybe_unused]] scene::Scene pushed_box() {
  scene::Scene s = falling_box();
  s.walls[2].velocity = {-0.2, 0, 0};
  return s;
}

template <class Space, class P>
void expect_collision_physics(double e_tol, double t_tol) {
  const double r = 1e-3, v0 = 1.0, e = 0.75;
  Numerics n;
  n.precision = P::tag;
  const Measured m = pair_collision<Space, P>(e, r, r, v0, n);
  const double t_hertz = hertz_duration(damping_for_restitution(e), mass_of(r) / 2, r / 2, v0);
  printf("[ measured ] %s: e %.6f (rel err %.2e), duration rel err %.2e\n", precision_name(P::tag),
         m.restitution, m.restitution / e - 1, m.duration / t_hertz - 1);
  EXPECT_NEAR(m.restitution / e, 1, e_tol);
  EXPECT_NEAR(m.duration / t_hertz, 1, t_tol);
}

template <class Space, class P>
void expect_fig1_stop(double tol) {
  Numerics n;
  n.precision = P::tag;
  for (auto model : {RollingModel::Cdt, RollingModel::Epsd}) {
    const RollingRun run = rolling_stops<Space, P>(model, {15}, n);
    const double exact = fig1::exact(15).s;
    printf("[ measured ] %s %s: stop %.6f m, exact %.6f m (rel err %.2e)\n", precision_name(P::tag),
           model == RollingModel::Cdt ? "CDT" : "EPSD", run.spheres[0].distance, exact,
           run.spheres[0].distance / exact - 1);
    EXPECT_NEAR(run.spheres[0].distance / exact, 1, tol);
  }
}

} // namespace

TEST(FloatContactLaw, MatchesTheDoubleLawToFloatRounding) {
  expect_float_law_matches<kNoRolling>(RollingModel::None);
  expect_float_law_matches<kCdtBit>(RollingModel::Cdt);
  expect_float_law_matches<kEpsdBit>(RollingModel::Epsd);
}

TEST(FloatContactLaw, PairParamsConvertEveryField) {
  PairParams p{1, 2, 3, 4, 5, 6, 7, RollingModel::Epsd};
  const PairParamsT<float> f = p.as<float>();
  EXPECT_EQ(f.e_star, 1.f);
  EXPECT_EQ(f.g_star, 2.f);
  EXPECT_EQ(f.gamma_n, 3.f);
  EXPECT_EQ(f.sqrt_st_over_sn, 4.f);
  EXPECT_EQ(f.mu, 5.f);
  EXPECT_EQ(f.mu_r, 6.f);
  EXPECT_EQ(f.rolling_damping, 7.f);
  EXPECT_EQ(f.rolling, RollingModel::Epsd);
}

TYPED_TEST(PrecisionRuns, CollisionsKeepRestitutionAndDuration) {
#if defined(ROLLDEM_WITH_MIXED)
  expect_collision_physics<TypeParam, MixedPrecision>(5e-3, 2e-2);
#endif
#if defined(ROLLDEM_WITH_FLOAT)
  expect_collision_physics<TypeParam, FloatPrecision>(5e-3, 2e-2);
#endif
}

TYPED_TEST(PrecisionRuns, Fig1SphereStopsWhereTheRigidBodyDoes) {
#if defined(ROLLDEM_WITH_MIXED)
  expect_fig1_stop<TypeParam, MixedPrecision>(1e-3);
#endif
#if defined(ROLLDEM_WITH_FLOAT)
  expect_fig1_stop<TypeParam, FloatPrecision>(1e-3);
#endif
}

#if defined(ROLLDEM_WITH_MIXED)
TYPED_TEST(PrecisionRuns, MixedStoresForcesAndHistoriesInFloat) {
  Simulation<TypeParam, MixedPrecision> sim(simulation_config(pushed_box()));
  using Sim = Simulation<TypeParam, MixedPrecision>;
  static_assert(std::is_same_v<typename Sim::Particles::state_type, double>);
  static_assert(std::is_same_v<typename Sim::Particles::force_type, float>);
  static_assert(
      std::is_same_v<typename std::decay_t<decltype(sim.particles().force)>::non_const_value_type,
                     float>);
  static_assert(
      std::is_same_v<
          typename std::decay_t<decltype(sim.neighbors().cur.shear)>::non_const_value_type, float>);
  EXPECT_NE(sim.kernel_name().find("precision=mixed"), std::string::npos) << sim.kernel_name();
  advance(sim, 200);
  for (double x : positions(sim))
    EXPECT_TRUE(std::isfinite(x));
}

TYPED_TEST(PrecisionRuns, MixedCheckpointContinuesBitForBitAndOthersAreRefused) {
  using Mixed = Simulation<TypeParam, MixedPrecision>;
  const auto config = simulation_config(pushed_box());
  Mixed a(config);
  advance(a, 150);
  std::stringstream saved;
  a.write_checkpoint(saved);
  Mixed b(config);
  b.read_checkpoint(saved);
  advance(a, 150);
  advance(b, 150);
  EXPECT_EQ(positions(a), positions(b));

  Simulation<TypeParam> d(config);
  std::stringstream of_double;
  d.write_checkpoint(of_double);
  Mixed c(config);
  const auto before = positions(c);
  EXPECT_THROW(c.read_checkpoint(of_double), checkpoint::Error);
  EXPECT_EQ(positions(c), before); // a refused checkpoint leaves the simulation as it was
}
#endif

#if defined(KOKKOS_ENABLE_OPENMP) && (defined(ROLLDEM_WITH_MIXED) || defined(ROLLDEM_WITH_FLOAT))
// Serial and OpenMP (2 threads: the default pool) in the same precision: the same bits.
template <class P>
void expect_backends_agree() {
  const auto config = simulation_config(pushed_box());
  Simulation<Kokkos::Serial, P> s(config);
  Simulation<Kokkos::OpenMP, P> o(config);
  advance(s, 300);
  advance(o, 300);
  EXPECT_EQ(positions(s), positions(o)) << precision_name(P::tag);
}
TEST(PrecisionBackends, SerialAndOpenMPAgreeBitForBit) {
#if defined(ROLLDEM_WITH_MIXED)
  expect_backends_agree<MixedPrecision>();
#endif
#if defined(ROLLDEM_WITH_FLOAT)
  expect_backends_agree<FloatPrecision>();
#endif
}
#endif
