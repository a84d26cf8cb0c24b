// contact_law = "hooke" (LAMMPS gran/hooke/history) on every backend: the law called directly
// (normal spring and dashpot per unit m*, limit_damping, the Coulomb cap and LAMMPS's history
// rescaling, EPSD's stiffness kn), the mixing rule, the scene's keys, dt = "auto" from the
// collision time, and collisions through Simulation against the linear spring-dashpot's exact
// solution (validate/hooke_collision.hpp).
//
// Tolerances. The law: closed forms evaluated on the host in another order, 1e-13 relative
// (rounding). The collisions at the default step dt = t_c / 50, the pair placed touching (the
// contact starts on a step): the undamped law is second order, duration and rebounds within 2e-3
// (measured ~2e-4 and below). The linear dashpot switches on with a jump (m* gamma_n v0 at first
// touch) and, without limit_damping, off with one (its pull m* gamma_n e v0 at separation);
// velocity Verlet's trapezoidal impulse counts half a step of each where the exact one has 0 to
// 1 step, so the restitution is first order: |e_sim - e| <= gamma_n dt (1 + e) / 2 without
// limit_damping, gamma_n dt / 2 with it (+ 2e-3 e), as LAMMPS's (restitution_bound in
// validate/hooke_collision.hpp), and a step 4x finer cuts the error at least 3x. The tangential
// law in the sticking limit follows the normal one step by step, so its rebound is checked
// against -e_sim to 2e-3. A wrong convention (gamma_n per unit m_i instead of
// m*, gamma_n instead of gamma_n / 2 in t_c, limit_damping's zero at the wrong place) misses by
// several times these bounds (the duration: 10x the measured error): the tests check that too.
#include "backends.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/contact_table.hpp"
#include "scene/scene.hpp"
#include "setup/mixing_rules.hpp"
#include "setup/simulation_config.hpp"
#include "validate/hooke_collision.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation;

constexpr double kRound = 1e-13;
constexpr double kCollisionTol = 2e-3;

template <class T>
class Hooke : public ::testing::Test {};
TYPED_TEST_SUITE(Hooke, rolldem::test::Backends, BackendNames);

struct Outcome {
  ContactResult r;
  Vec3 shear, spring;
};

// contact_force<F, D, R, HookeLaw> on `Space`, one thread.
template <class Space, bool F, bool D, RollingModels R>
Outcome hooke_force(const PairParams& p, const ContactKinematics& kin, double dt, Vec3 shear,
                    Vec3 spring = {0, 0, 0}) {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  Kokkos::View<Outcome*, Dev> out("out", 1);
  Kokkos::parallel_for(
      "test::hooke_force", Kokkos::RangePolicy<Space>(0, 1), KOKKOS_LAMBDA(const int) {
        Vec3 s = shear, r = spring;
        const ContactResult c = contact_force<F, D, R, HookeLaw>(p, kin, dt, s, r);
        out(0) = Outcome{c, s, r};
      });
  Kokkos::fence();
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out)(0);
}

PairParams hooke_pair(double kn, double kt, double gn, double gt, double mu, bool limit) {
  PairParams p;
  p.e_star = kn;
  p.g_star = kt;
  p.gamma_n = gn;
  p.sqrt_st_over_sn = gt;
  p.mu = mu;
  p.limit_damping = limit ? 1 : 0;
  return p;
}

ContactKinematics kinematics(double delta, Vec3 dv) {
  ContactKinematics c{};
  c.n = {1, 0, 0};
  c.delta = delta;
  c.lever = 1e-3;
  c.r_eff = 0.5e-3;
  c.m_eff = 2e-6;
  c.inertia_eff = 1e-12;
  c.inertia_roll = 3.5e-12;
  c.dv = dv;
  c.dv_pred = dv;
  return c;
}

double rel(double a, double b) {
  return std::fabs(a - b) / std::fabs(b);
}

// gamma_n giving restitution e for kn and m*: beta / omega_d = -ln(e) / pi.
double gamma_for(double e, double kn, double m_star) {
  const double q = -std::log(e) / kPi;
  const double wd = std::sqrt(kn / m_star) / std::sqrt(1 + q * q);
  return 2 * q * wd;
}

} // namespace

TYPED_TEST(Hooke, NormalForceIsTheSpringAndTheDashpotPerUnitEffectiveMass) {
  const double kn = 1e4, gn = 3e3, delta = 2e-5;
  const ContactKinematics c = kinematics(delta, {0.3, 0, 0}); // approaching: v_n = 0.3
  const PairParams p = hooke_pair(kn, 2 * kn / 7, gn, gn / 2, 0, true);
  const Outcome o = hooke_force<TypeParam, false, true, kNoRolling>(p, c, 1e-7, {0, 0, 0});
  const double fn = kn * delta + c.m_eff * gn * 0.3;
  EXPECT_LT(rel(o.r.fn, fn), kRound);
  EXPECT_LT(rel(-o.r.force.x, fn), kRound);
  // Undamped instantiation: the spring alone, whatever gamma_n says.
  const Outcome u = hooke_force<TypeParam, false, false, kNoRolling>(p, c, 1e-7, {0, 0, 0});
  EXPECT_LT(rel(u.r.fn, kn * delta), kRound);
}

TYPED_TEST(Hooke, LimitDampingDecidesWhetherTheDashpotMayPull) {
  const double kn = 1e4, gn = 3e4, delta = 1e-6;
  const ContactKinematics c = kinematics(delta, {-0.5, 0, 0}); // separating fast
  const double fn = kn * delta - c.m_eff * gn * 0.5;           // < 0
  ASSERT_LT(fn, 0);
  const Outcome lim = hooke_force<TypeParam, true, true, kNoRolling>(
      hooke_pair(kn, 2 * kn / 7, gn, 0, 0.5, true), c, 1e-7, {0, 0, 0});
  EXPECT_EQ(lim.r.fn, 0.0);
  EXPECT_EQ(lim.r.force.x, 0.0);
  const Outcome lammps = hooke_force<TypeParam, true, true, kNoRolling>(
      hooke_pair(kn, 2 * kn / 7, gn, 0, 0.5, false), c, 1e-7, {0, 0, 0});
  EXPECT_LT(rel(lammps.r.fn, fn), kRound);
  EXPECT_LT(rel(lammps.r.force.x, -fn), kRound); // pulls i toward j (+x)
}

TYPED_TEST(Hooke, CoulombCapRescalesTheHistoryAsLammps) {
  const double kn = 1e4, kt = 3e3, gn = 1e3, gt = 800, mu = 0.4, delta = 2e-5, dt = 1e-7;
  ContactKinematics c = kinematics(delta, {0.1, 0.2, 0});
  const PairParams p = hooke_pair(kn, kt, gn, gt, mu, true);
  // Sticking: f_t = -(kt xi + m* gamma_t u_t), xi = xi0 + dt u_t.
  const Vec3 xi0{0, 1e-7, 0};
  const Outcome s = hooke_force<TypeParam, true, true, kNoRolling>(p, c, dt, xi0);
  const Vec3 xi1 = xi0 + dt * Vec3{0, 0.2, 0};
  const double ft = -(kt * xi1.y + c.m_eff * gt * 0.2);
  const double fn = kn * delta + c.m_eff * gn * 0.1;
  ASSERT_LT(std::fabs(ft), mu * fn);
  EXPECT_LT(rel(s.r.force.y, ft), kRound);
  EXPECT_LT(rel(s.shear.y, xi1.y), kRound);
  // Sliding: |f_t| = mu F_n, and the history is LAMMPS's
  // shear = (mu F_n / |f|) (shear + m* gamma_t u / kt) - m* gamma_t u / kt.
  const Vec3 big{0, 1e-3, 0};
  const Outcome l = hooke_force<TypeParam, true, true, kNoRolling>(p, c, dt, big);
  const double xi = big.y + dt * 0.2, damp = c.m_eff * gt * 0.2 / kt;
  const double f_trial = kt * xi + c.m_eff * gt * 0.2;
  EXPECT_LT(rel(-l.r.force.y, mu * fn), kRound);
  EXPECT_LT(rel(l.shear.y, (mu * fn / f_trial) * (xi + damp) - damp), 1e-12);
}

TYPED_TEST(Hooke, EpsdRollingStiffnessIsKn) {
  // EPSD: k_r = 2.25 S_n mu_r^2 r^2 with S_n = kn for Hooke (Hertz: 2 E* sqrt(R* delta)).
  const double kn = 1e4, mu_r = 0.2, dt = 1e-7;
  ContactKinematics c = kinematics(1e-5, {0, 0, 0});
  c.w_rel = {0, 0, 10}; // rolling about z (n = x)
  PairParams p = hooke_pair(kn, 2 * kn / 7, 0, 0, 0.5, true);
  p.mu_r = mu_r;
  p.rolling = RollingModel::Epsd;
  const Outcome o = hooke_force<TypeParam, true, false, kEpsdBit>(p, c, dt, {0, 0, 0});
  const double k_r = 2.25 * kn * mu_r * mu_r * c.r_eff * c.r_eff;
  EXPECT_LT(rel(o.spring.z, -k_r * dt * 10), kRound);
}

TEST(HookeTable, MixingRuleAndInteractions) {
  scene::Scene s;
  s.source = "test";
  s.simulation.contact_law = scene::ContactLawKind::Hooke;
  scene::Material a, b;
  a.name = "a";
  a.density = b.density = 2500;
  a.kn = 1e4, a.kt = 2e4 / 7, a.gamma_n = 100, a.gamma_t = 50, a.friction_angle_deg = 30;
  b.name = "b";
  b.kn = 3e4, b.kt = 1e4, b.gamma_n = 300, b.gamma_t = 0, b.friction_angle_deg = 20;
  s.materials = {a, b};
  ContactTable t = build_contact_table(s);
  EXPECT_EQ(t.law, ContactLawKind::Hooke);
  EXPECT_EQ(features_of(t).law, ContactLawKind::Hooke);
  EXPECT_DOUBLE_EQ(t.at(0, 0).kn(), 1e4); // a material with itself: its own springs
  EXPECT_DOUBLE_EQ(t.at(0, 0).kt(), 2e4 / 7);
  EXPECT_DOUBLE_EQ(t.at(0, 1).kn(), 2 * 1e4 * 3e4 / 4e4); // in series
  EXPECT_DOUBLE_EQ(t.at(1, 0).kt(), 2 * (2e4 / 7) * 1e4 / (2e4 / 7 + 1e4));
  EXPECT_DOUBLE_EQ(t.at(0, 1).hooke_gamma_n(), 200); // averaged
  EXPECT_DOUBLE_EQ(t.at(0, 1).hooke_gamma_t(), 25);
  EXPECT_EQ(t.at(0, 1).limit_damping, 1);
  // An interaction's kn brings kt = 2/7 kn, its gamma_n gamma_t = gamma_n / 2 (LAMMPS's NULL).
  scene::Interaction in;
  in.materials = {"a", "b"};
  in.kn = 7e3;
  in.gamma_n = 40;
  s.interactions = {in};
  s.simulation.limit_damping = false;
  t = build_contact_table(s);
  EXPECT_DOUBLE_EQ(t.at(1, 0).kn(), 7e3);
  EXPECT_DOUBLE_EQ(t.at(1, 0).kt(), 2e3);
  EXPECT_DOUBLE_EQ(t.at(1, 0).hooke_gamma_t(), 20);
  EXPECT_EQ(t.at(1, 0).limit_damping, 0);
  // Damping is on when only gamma_t is (Hertz reads that field as a stiffness ratio).
  for (auto* m : {&s.materials[0], &s.materials[1]})
    m->gamma_n = 0, m->gamma_t = 10;
  s.interactions.clear();
  EXPECT_TRUE(features_of(build_contact_table(s)).damping);
}

TEST(HookeScene, KeysAndAutoStep) {
  const std::string text = R"([simulation]
duration = 1
contact_law = "hooke"
limit_damping = false
[[materials]]
name = "g"
density = 2500
kn = 1e4
gamma_n = 2000
friction_angle_deg = 20
[[particles]]
radius = 1e-3
position = [0, 0, 0]
material = "g"
[[particles]]
radius = 2e-3
position = [0.01, 0, 0]
material = "g"
)";
  const scene::Scene s = scene::parse_scene_string(text, "hooke.toml");
  EXPECT_EQ(s.simulation.contact_law, scene::ContactLawKind::Hooke);
  EXPECT_FALSE(s.simulation.limit_damping);
  EXPECT_DOUBLE_EQ(s.materials[0].kt, 2e4 / 7);
  EXPECT_DOUBLE_EQ(s.materials[0].gamma_t, 1000);
  const SimulationConfig c = simulation_config(s);
  // The lightest pair is the small sphere with itself: m* = m/2.
  const double m_star = 0.5 * mass_of(1e-3);
  const double t_c = kPi / std::sqrt(1e4 / m_star - 1e6);
  EXPECT_NEAR(c.dt, t_c / 50, 1e-12 * t_c);
  EXPECT_EQ(c.rayleigh_time, 0.0); // no moduli: not the Rayleigh time
  // A Hertz key in a hooke scene, a hooke key in a Hertz scene: refused at the key.
  auto fails = [](const std::string& t, const std::string& what) {
    try {
      scene::parse_scene_string(t, "bad.toml");
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << what;
  };
  std::string hertz_key = text;
  hertz_key.replace(hertz_key.find("kn = 1e4"), 8, "youngs_modulus = 1e9");
  fails(hertz_key, "youngs_modulus is a key of contact_law = \"hertz\"");
  std::string no_law = text;
  no_law.replace(no_law.find("contact_law = \"hooke\"\nlimit_damping = false\n"), 44, "");
  fails(no_law, "kn is a key of contact_law = \"hooke\"");
  // Overdamped: no collision time for dt = "auto".
  std::string over = text;
  over.replace(over.find("gamma_n = 2000"), 14, "gamma_n = 1e6");
  EXPECT_THROW(simulation_config(scene::parse_scene_string(over, "over.toml")), scene::SceneError);
}

TYPED_TEST(Hooke, HeadOnCollisionLastsTcAndRestitutesExp) {
  for (double ratio : {1.0, 1.5})
    for (double e : {1.0, 0.8, 0.5}) {
      HookeCase c;
      c.r2 = ratio * c.r1;
      const double m_star = hooke_m_star(c);
      c.gamma_n = e < 1 ? gamma_for(e, c.kn, m_star) : 0;
      const HookeExact ex = hooke_exact(c.kn, c.gamma_n, m_star);
      ASSERT_NEAR(ex.restitution, e, 1e-12);
      const HookeMeasured m = hooke_collision<TypeParam>(c);
      const double bound = restitution_bound(c, m.dt, e) + kCollisionTol * e; // first order
      printf("[ measured ] hooke r2/r1=%.1f e=%.2f: e_sim=%.7f (err %.2e, bound %.2e), duration "
             "%.6e s vs %.6e s (rel err %.2e), %d steps\n",
             ratio, e, m.restitution, m.restitution - e, bound, m.duration, ex.duration,
             m.duration / ex.duration - 1, m.steps_in_contact);
      EXPECT_NEAR(m.restitution, ex.restitution, bound);
      EXPECT_NEAR(m.duration, ex.duration, kCollisionTol * ex.duration);
      EXPECT_GE(m.steps_in_contact, 45); // dt = t_c / 50
      EXPECT_LE(std::fabs(m.momentum_after - m.momentum_before), 1e-12 * m.momentum_scale);
      if (e < 1) {
        // The conventions this must not be: gamma_n per unit mass of one sphere (LAMMPS's is per
        // unit m*), and gamma_n (not gamma_n / 2) in omega_d.
        const double m1 = mass_of(c.r1);
        const HookeExact per_m1 = hooke_exact(c.kn, c.gamma_n * m1 / m_star, m_star);
        const double wd_wrong = std::sqrt(c.kn / m_star - c.gamma_n * c.gamma_n);
        EXPECT_GT(std::fabs(m.restitution - per_m1.restitution), 5 * bound);
        EXPECT_GT(std::fabs(m.duration - kPi / wd_wrong), 10 * std::fabs(m.duration - ex.duration));
      }
    }
}

TYPED_TEST(Hooke, CollisionErrorsFallWithTheStep) {
  // limit_damping: the force is continuous at the end, so only the dashpot's switch-on jump is
  // left, and the restitution's error is cleanly first order; the duration second order.
  HookeCase c;
  c.limit_damping = true;
  const double m_star = hooke_m_star(c);
  c.gamma_n = gamma_for(0.6, c.kn, m_star);
  const HookeExact ex = hooke_limited(c.kn, c.gamma_n, m_star);
  const HookeMeasured coarse = hooke_collision<TypeParam>(c);
  const HookeMeasured fine = hooke_collision<TypeParam>(c, Numerics{0.2 / 4});
  const double ec = std::fabs(coarse.restitution - ex.restitution);
  const double ef = std::fabs(fine.restitution - ex.restitution);
  const double tc = std::fabs(coarse.duration / ex.duration - 1);
  const double tf = std::fabs(fine.duration / ex.duration - 1);
  printf("[ measured ] hooke limit_damping e=0.6: restitution err %.2e (t_c/50) -> %.2e (t_c/200), "
         "bound gamma_n dt/2 %.2e; duration rel err %.2e -> %.2e\n",
         ec, ef, restitution_bound(c, coarse.dt, ex.restitution), tc, tf);
  EXPECT_LT(ec, restitution_bound(c, coarse.dt, ex.restitution));
  EXPECT_LT(ef, ec / 3);
  EXPECT_LT(tc, kCollisionTol);
  EXPECT_LT(tf, std::max(tc / 3, 1e-5));
}

TYPED_TEST(Hooke, LimitDampingEndsTheContactWhereTheForceVanishes) {
  HookeCase c;
  c.limit_damping = true;
  const double m_star = hooke_m_star(c);
  c.gamma_n = gamma_for(0.5, c.kn, m_star);
  const HookeExact lim = hooke_limited(c.kn, c.gamma_n, m_star);
  const HookeExact lammps = hooke_exact(c.kn, c.gamma_n, m_star);
  const HookeMeasured m = hooke_collision<TypeParam>(c);
  const double bound =
      restitution_bound(c, m.dt, lim.restitution) + kCollisionTol * lim.restitution;
  printf("[ measured ] hooke limit_damping e=0.5: e_sim=%.7f vs %.7f (err %.2e, bound %.2e; "
         "LAMMPS's default gives %.4f), duration rel err %.2e\n",
         m.restitution, lim.restitution, m.restitution - lim.restitution, bound, lammps.restitution,
         m.duration / lim.duration - 1);
  EXPECT_NEAR(m.restitution, lim.restitution, bound);
  EXPECT_NEAR(m.duration, lim.duration, kCollisionTol * lim.duration);
  EXPECT_GT(lim.restitution - lammps.restitution, 3 * bound); // a different answer
  EXPECT_GT(lammps.duration - lim.duration, 25 * kCollisionTol * lim.duration);
}

TYPED_TEST(Hooke, ObliqueStickingCollisionReversesTheContactVelocity) {
  // kt = 2/7 kn and gamma_t = 2/7 gamma_n: the tangential motion follows the normal one, so the
  // contact point's tangential velocity ends at -e u0 and |F_t| / F_n = (2/7) u0 / v_n < mu. The
  // discrete tangential motion follows the discrete normal one too: against -e_sim to 2e-3 (the
  // restitution itself to its first-order bound, as head on).
  for (double ratio : {1.0, 1.5})
    for (double e : {1.0, 0.7}) {
      HookeCase c;
      c.r2 = ratio * c.r1;
      c.v_t = 0.1;
      c.mu = 0.5;
      const double m_star = hooke_m_star(c);
      c.gamma_n = e < 1 ? gamma_for(e, c.kn, m_star) : 0;
      c.gamma_t = 2.0 / 7.0 * c.gamma_n;
      const HookeMeasured m = hooke_collision<TypeParam>(c);
      const double ratio_exact = 2.0 / 7.0 * c.v_t / c.v_n;
      printf("[ measured ] hooke oblique r2/r1=%.1f e=%.1f: tangential rebound %.7f vs %.7f (err "
             "%.2e; against -e_sim %.2e), normal e %.7f, max |F_t|/F_n %.5f vs %.5f\n",
             ratio, e, m.tangential_rebound, -e, m.tangential_rebound + e,
             m.tangential_rebound + m.restitution, m.restitution, m.max_force_ratio, ratio_exact);
      EXPECT_NEAR(m.tangential_rebound, -m.restitution, kCollisionTol);
      EXPECT_NEAR(m.restitution, e, restitution_bound(c, m.dt, e) + kCollisionTol * e);
      EXPECT_LT(m.max_force_ratio, c.mu); // it stuck throughout
      EXPECT_NEAR(m.max_force_ratio, ratio_exact, 2e-2 * ratio_exact);
    }
}

TYPED_TEST(Hooke, SlidingCollisionKeepsTheCoulombRatio) {
  // mu below (2/7) u0 / v_n: it slides throughout, |F_t| = mu F_n, and the tangential impulse
  // mu m* (1 + e) v_n slows the contact point by 3.5 mu (1 + e) v_n (m_t = 2/7 m*): 1 -> 0.3.
  HookeCase c;
  c.v_t = 1.0;
  c.mu = 0.1;
  const HookeMeasured m = hooke_collision<TypeParam>(c);
  const double rebound = (c.v_t - 3.5 * c.mu * 2 * c.v_n) / c.v_t;
  printf("[ measured ] hooke sliding: max |F_t|/F_n %.6f (mu 0.1), tangential rebound %.6f vs "
         "%.6f\n",
         m.max_force_ratio, m.tangential_rebound, rebound);
  EXPECT_NEAR(m.max_force_ratio, c.mu, 1e-9);
  EXPECT_NEAR(m.tangential_rebound, rebound, kCollisionTol);
}

// The falling box (validate/scene_builders.hpp: walls, friction, CDT and EPSD, three materials)
// under the Hooke law: Serial and OpenMP agree as they do for Hertz (test_backends_agree), and
// the run is not trivial (contacts, walls, dissipation).
TEST(HookeBackends, SerialAndOpenMPAgreeOnTheFallingBox) {
#ifdef KOKKOS_ENABLE_OPENMP
  scene::Scene s = falling_box();
  s.simulation.contact_law = scene::ContactLawKind::Hooke;
  for (auto& m : s.materials) {
    m.kn = m.name == "wall" ? 3e4 : 1e4;
    m.kt = 2.0 / 7.0 * m.kn;
    m.gamma_n = 1e4;
    m.gamma_t = 0.5 * m.gamma_n;
  }
  auto run = [&](auto space, std::vector<double>& x, double& ke, std::string& kernel) {
    using Space = decltype(space);
    Simulation<Space> sim(simulation_config(s));
    kernel = sim.kernel_name();
    for (int k = 0; k < 4000; ++k)
      sim.step(k % 50 == 0);
    auto xh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
    for (const int i : sim.index_of_ids())
      for (int d = 0; d < 3; ++d)
        x.push_back(xh(i, d));
    ke = sim.kinetic_energy();
  };
  std::vector<double> xa, xb;
  double ka = 0, kb = 0;
  std::string na, nb;
  run(Kokkos::Serial(), xa, ka, na);
  run(Kokkos::OpenMP(), xb, kb, nb);
  EXPECT_EQ(na, "contact<law=hooke,friction=on,damping=on,rolling=mixed,walls=fixed>");
  EXPECT_EQ(na, nb);
  double dx = 0;
  for (size_t i = 0; i < xa.size(); ++i)
    dx = std::max(dx, std::fabs(xa[i] - xb[i]));
  Simulation<Kokkos::Serial> fresh(simulation_config(s));
  printf("[ measured ] hooke falling box: max |dx| Serial vs OpenMP %.3e m, KE %.6e -> %.6e J\n",
         dx, fresh.kinetic_energy(), ka);
  EXPECT_LE(dx, 1e-12);
  EXPECT_NEAR(ka, kb, 1e-12 * ka);
  EXPECT_LT(ka, 0.9 * fresh.kinetic_energy());
#else
  GTEST_SKIP() << "OpenMP is not enabled in this Kokkos";
#endif
}
