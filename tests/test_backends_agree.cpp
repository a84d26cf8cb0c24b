// Serial and OpenMP advance the same scene identically, and the kernel dispatch picks the
// instantiation a scene's features need.
//
// Backend agreement: rows of the Verlet list are sorted by neighbour index and every particle
// sums its own contacts in row order (no atomics), and the integrator is per particle, so the
// positions must agree bit for bit; the assertion allows 1e-12 m (1e-9 of a radius) only so that
// a failure message shows the size of any difference. Quantities built by parallel reductions
// (kinetic energy, wall loads) may differ in the order of additions: 1e-12 relative.
#include "backends.hpp"
#include "kernels/contact_table.hpp"
#include "kernels/force_dispatch.hpp"
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"
#include "setup/mixing_rules.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace rolldem;

scene::Material material(const std::string& name, double psi, scene::RollingModel model,
                         double e = 0.75, double phi = 30) {
  return validation::glass_material(name, e, phi, psi, model);
}

scene::Wall wall(const std::string& name, scene::Vec3d point, scene::Vec3d normal) {
  return validation::plane_wall(name, point, normal, "wall");
}

struct State {
  std::vector<double> x, v, w;
  double ke = 0;
  std::vector<WallLoad> loads; // every recording step, all walls
  long builds = 0, sorts = 0;
  std::string kernel;
};

// Final state in particle id order (spatial sorting renumbers the particles in memory).
// reopen: after every step, drop the opening the particle launch left pending for the next
// (Simulation::particles() does), so that every step opens from the particle Views.
template <class Space>
State run(const scene::Scene& s, int steps, long sort_interval = -1, bool reopen = false) {
  Simulation<Space> sim(simulation_config(s));
  if (sort_interval >= 0)
    sim.set_sort_interval(sort_interval);
  State st;
  st.kernel = sim.kernel_name();
  for (int k = 1; k <= steps; ++k) {
    const bool record = k % 50 == 0; // every 50th step records the wall loads
    sim.step(record);
    if (record)
      for (const auto& l : sim.wall_loads())
        st.loads.push_back(l);
    if (reopen)
      (void)sim.particles();
  }
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().omega);
  for (const int i : sim.index_of_ids())
    for (int d = 0; d < 3; ++d) {
      st.x.push_back(x(i, d));
      st.v.push_back(v(i, d));
      st.w.push_back(w(i, d));
    }
  st.ke = sim.kinetic_energy();
  st.builds = sim.neighbors().builds;
  st.sorts = sim.sorts();
  return st;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

scene::Scene two_spheres(const std::vector<scene::Material>& mats) {
  scene::Scene s;
  s.source = "test";
  s.materials = mats;
  scene::Particle p;
  p.radius = 1e-3;
  p.material = mats[0].name;
  p.position = {0, 0, 0};
  s.particles.push_back(p);
  p.position = {3e-3, 0, 0};
  p.material = mats.back().name;
  s.particles.push_back(p);
  return s;
}

template <class T>
class Dispatch : public ::testing::Test {};
TYPED_TEST_SUITE(Dispatch, rolldem::test::Backends, BackendNames);

} // namespace

TEST(BackendsAgree, SerialAndOpenMPGiveTheSamePositions) {
#ifdef KOKKOS_ENABLE_OPENMP
  const scene::Scene s = validation::falling_box();
  const int steps = 4000;
  const State a = run<Kokkos::Serial>(s, steps);
  const State b = run<Kokkos::OpenMP>(s, steps);
  EXPECT_EQ(a.kernel, "contact<friction=on,damping=on,rolling=mixed,walls=fixed>");
  EXPECT_EQ(a.kernel, b.kernel);
  const double dx = max_abs_diff(a.x, b.x), dv = max_abs_diff(a.v, b.v),
               dw = max_abs_diff(a.w, b.w);
  int wall_contacts = 0;
  for (const auto& l : a.loads)
    wall_contacts += l.contacts;
  printf("[ measured ] %zu spheres, %d steps, OpenMP threads %d, %ld list builds, %d wall "
         "contacts over the recorded steps: max |dx| = %.3e m, |dv| = %.3e m/s, |dw| = %.3e rad/s, "
         "KE %.6e vs %.6e J\n",
         s.particles.size(), steps, Kokkos::OpenMP::concurrency(), a.builds, wall_contacts, dx, dv,
         dw, a.ke, b.ke);
  EXPECT_LE(dx, 1e-12);
  EXPECT_LE(dv, 1e-12);
  EXPECT_LE(dw, 1e-9); // spins are ~100 rad/s: 1e-11 relative
  EXPECT_EQ(a.builds, b.builds);
  EXPECT_NEAR(a.ke, b.ke, 1e-12 * a.ke);
  ASSERT_EQ(a.loads.size(), b.loads.size());
  for (size_t k = 0; k < a.loads.size(); ++k) {
    EXPECT_EQ(a.loads[k].contacts, b.loads[k].contacts) << "record " << k;
    const double f = norm(a.loads[k].force) + 1e-30;
    EXPECT_LE(norm(a.loads[k].force - b.loads[k].force), 1e-12 * f) << "record " << k;
    EXPECT_EQ(a.loads[k].max_contact_z, b.loads[k].max_contact_z) << "record " << k;
  }
  // The run is not trivial: the list was rebuilt, particles touch walls, energy was dissipated.
  EXPECT_GT(a.builds, 2);
  EXPECT_GT(wall_contacts, 20);
  Simulation<Kokkos::Serial> fresh(simulation_config(s));
  EXPECT_LT(a.ke, 0.9 * fresh.kinetic_energy());
#else
  GTEST_SKIP() << "OpenMP is not enabled in this Kokkos";
#endif
}

// The particle launch opens the next step in place (integrator.hpp, predict_row); opening it
// from the particle Views instead (predict_rows) must give the same bits, through list
// rebuilds and spatial sorts (every 100 steps here), recorded loads included.
TYPED_TEST(Dispatch, PendingOpeningEqualsOpeningFromTheParticleViews) {
  const scene::Scene s = validation::falling_box();
  const int steps = 1500;
  const State a = run<TypeParam>(s, steps, 100);
  const State b = run<TypeParam>(s, steps, 100, true);
  printf("[ measured ] %zu spheres, %d steps: %ld list builds, %ld sorts\n", s.particles.size(),
         steps, a.builds, a.sorts);
  EXPECT_GT(a.builds, 2);
  EXPECT_GT(a.sorts, 0);
  EXPECT_EQ(a.builds, b.builds);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  ASSERT_EQ(a.loads.size(), b.loads.size());
  for (size_t k = 0; k < a.loads.size(); ++k) {
    EXPECT_EQ(a.loads[k].force.x, b.loads[k].force.x) << "record " << k;
    EXPECT_EQ(a.loads[k].force.z, b.loads[k].force.z) << "record " << k;
    EXPECT_EQ(a.loads[k].contacts, b.loads[k].contacts) << "record " << k;
  }
}

// A velocity written between steps through Simulation::particles() is the one the next step
// drifts with: x(t+dt) = x + dt (v + dt/2 F/m), exactly as the integrator rounds it.
TYPED_TEST(Dispatch, AVelocityWrittenBetweenStepsIsTheOneTheNextStepUses) {
  Simulation<TypeParam> sim(simulation_config(validation::falling_box()));
  sim.set_sort_interval(0); // indices stay put between the two reads
  for (int k = 0; k < 200; ++k)
    sim.step();
  const auto& p = sim.particles();
  // Copies (on host backends a mirror view would be the simulation's own memory).
  const auto copy = [](const auto& view) {
    auto c = Kokkos::create_mirror(Kokkos::HostSpace(), view);
    Kokkos::deep_copy(c, view);
    return c;
  };
  auto v = copy(p.v);
  const auto x0 = copy(p.x), f = copy(p.force);
  const auto im = copy(p.inv_mass);
  for (int i = 0; i < sim.n(); ++i)
    v(i, 0) += 0.01; // 1 cm/s along x
  Kokkos::deep_copy(p.v, v);
  sim.step();
  auto x1 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
  const double dt = sim.dt(), h = 0.5 * dt;
  for (int i = 0; i < sim.n(); ++i)
    for (int d = 0; d < 3; ++d)
      ASSERT_EQ(x1(i, d), x0(i, d) + dt * (v(i, d) + h * im(i) * f(i, d)))
          << "particle " << i << ", component " << d;
}

TYPED_TEST(Dispatch, ElasticFrictionlessSceneUsesThePlainKernel) {
  const scene::Scene s = two_spheres({material("m", 0, scene::RollingModel::None, 1.0, 0)});
  Simulation<TypeParam> sim(simulation_config(s));
  EXPECT_EQ(sim.kernel_name(), "contact<friction=off,damping=off,rolling=none,walls=fixed>");
  EXPECT_FALSE(sim.features().friction);
  EXPECT_FALSE(sim.features().damping);
  // A wall set moving switches to the moving-wall instantiation.
  scene::Scene sw = s;
  sw.walls = {wall("floor", {0, 0, -2e-3}, {0, 0, 1})};
  sw.materials.push_back(material("wall", 0, scene::RollingModel::None, 1.0, 0));
  Simulation<TypeParam> moving(simulation_config(sw));
  EXPECT_EQ(moving.kernel_name(), "contact<friction=off,damping=off,rolling=none,walls=fixed>");
  moving.set_wall_velocity(0, {0, 0, 0.01});
  EXPECT_EQ(moving.kernel_name(), "contact<friction=off,damping=off,rolling=none,walls=moving>");
  sw.walls[0].velocity = {0.01, 0, 0};
  Simulation<TypeParam> moving2(simulation_config(sw));
  EXPECT_EQ(moving2.kernel_name(), "contact<friction=off,damping=off,rolling=none,walls=moving>");
}

TYPED_TEST(Dispatch, FeaturesPickTheInstantiation) {
  {
    Simulation<TypeParam> sim(
        simulation_config(two_spheres({material("m", 0, scene::RollingModel::None, 0.5, 0)})));
    EXPECT_EQ(sim.kernel_name(), "contact<friction=off,damping=on,rolling=none,walls=fixed>");
  }
  {
    Simulation<TypeParam> sim(
        simulation_config(two_spheres({material("m", 10, scene::RollingModel::Cdt, 1.0, 30)})));
    EXPECT_EQ(sim.kernel_name(), "contact<friction=on,damping=off,rolling=cdt,walls=fixed>");
    // A stage switching friction off and rolling to EPSD re-picks the kernel.
    ContactTable t = sim.contact_table();
    for (auto& p : t.pairs) {
      p.mu = 0;
      p.rolling = RollingModel::Epsd;
    }
    sim.set_contact_table(t);
    EXPECT_EQ(sim.kernel_name(), "contact<friction=off,damping=off,rolling=epsd,walls=fixed>");
    EXPECT_TRUE(sim.neighbors().rolling_history); // EPSD needs the spring history
  }
  {
    scene::Scene s = two_spheres({material("a", 10, scene::RollingModel::Cdt),
                                  material("b", 10, scene::RollingModel::Epsd)});
    scene::Interaction in;
    in.materials = {"a", "b"};
    in.rolling_model = scene::RollingModel::Cdt;
    s.interactions = {in};
    Simulation<TypeParam> sim(simulation_config(s));
    EXPECT_EQ(sim.kernel_name(), "contact<friction=on,damping=on,rolling=mixed,walls=fixed>");
  }
}

// Host: features_of on mixed tables.
TEST(Features, MixedTables) {
  auto table = [](std::vector<scene::Material> mats, std::vector<scene::Interaction> ins = {}) {
    scene::Scene s;
    s.source = "test";
    s.materials = std::move(mats);
    s.interactions = std::move(ins);
    return build_contact_table(s);
  };
  using RM = scene::RollingModel;
  { // elastic, frictionless, no rolling
    const auto f =
        features_of(table({material("a", 0, RM::None, 1, 0), material("b", 0, RM::Cdt, 1, 0)}));
    EXPECT_FALSE(f.friction || f.damping || f.cdt || f.epsd || f.moving_walls);
    EXPECT_EQ(f.rolling(), kNoRolling);
  }
  { // friction on one material only: the mixed pair has mu = tan(30)/2 > 0
    const auto t = table({material("a", 0, RM::None, 1, 0), material("b", 0, RM::None, 1, 30)});
    EXPECT_EQ(t.at(0, 0).mu, 0.0);
    EXPECT_GT(t.at(0, 1).mu, 0.0);
    const auto f = features_of(t);
    EXPECT_TRUE(f.friction);
    EXPECT_FALSE(f.damping);
  }
  { // restitution < 1 on one side: the pair's mean is < 1
    const auto f =
        features_of(table({material("a", 0, RM::None, 1, 0), material("b", 0, RM::None, 0.9, 0)}));
    EXPECT_TRUE(f.damping);
  }
  { // psi > 0 with no model: no rolling resistance
    const auto t = table({material("a", 20, RM::None)});
    EXPECT_EQ(t.at(0, 0).rolling, RollingModel::None);
    EXPECT_FALSE(features_of(t).cdt || features_of(t).epsd);
  }
  { // a psi = 0 side does not vote: cdt (psi 10) with epsd (psi 0) -> the pair is CDT
    const auto t = table({material("a", 10, RM::Cdt), material("b", 0, RM::Epsd)});
    EXPECT_EQ(t.at(0, 1).rolling, RollingModel::Cdt);
    EXPECT_EQ(t.at(1, 1).rolling, RollingModel::None);
    const auto f = features_of(t);
    EXPECT_TRUE(f.cdt);
    EXPECT_FALSE(f.epsd);
    EXPECT_EQ(f.rolling(), kCdtBit);
  }
  { // two models with psi > 0 need an interaction; with it the table is mixed
    EXPECT_THROW(table({material("a", 10, RM::Cdt), material("b", 10, RM::Epsd)}),
                 scene::SceneError);
    scene::Interaction in;
    in.materials = {"b", "a"};
    in.rolling_model = RM::Epsd;
    const auto t = table({material("a", 10, RM::Cdt), material("b", 10, RM::Epsd)}, {in});
    EXPECT_EQ(t.at(0, 0).rolling, RollingModel::Cdt);
    EXPECT_EQ(t.at(1, 1).rolling, RollingModel::Epsd);
    EXPECT_EQ(t.at(0, 1).rolling, RollingModel::Epsd);
    const auto f = features_of(t);
    EXPECT_TRUE(f.cdt && f.epsd);
    EXPECT_EQ(f.rolling(), kCdtAndEpsd);
    EXPECT_EQ(force_kernel_name(f), "contact<friction=on,damping=on,rolling=mixed,walls=fixed>");
  }
  { // an interaction can switch friction and rolling off for one pair only
    scene::Interaction in;
    in.materials = {"a", "b"};
    in.friction_angle_deg = 0.0;
    in.rolling_angle_deg = 0.0;
    const auto t = table({material("a", 10, RM::Cdt), material("b", 10, RM::Cdt)}, {in});
    EXPECT_EQ(t.at(0, 1).mu, 0.0);
    EXPECT_EQ(t.at(0, 1).rolling, RollingModel::None);
    EXPECT_GT(t.at(0, 0).mu, 0.0);
    EXPECT_EQ(t.at(1, 1).rolling, RollingModel::Cdt);
  }
}

// Spatial sorting renumbers the particles (and moves their contact histories, with a sign change
// where a pair's owner changes) without changing the physics: the same run sorted at every list
// rebuild and sorted only once (at set-up, before any history exists) differ only by the order of
// force additions (rounding, amplified a little by the collisions over 4000 steps).
TEST(SpatialSort, KeepsThePhysics) {
  const scene::Scene s = validation::falling_box();
  const State never = run<Kokkos::Serial>(s, 4000, 0);
  const State always = run<Kokkos::Serial>(s, 4000, 1);
  EXPECT_LE(never.sorts, 1);
  EXPECT_GT(always.sorts, 5);
  const double dx = max_abs_diff(never.x, always.x), dv = max_abs_diff(never.v, always.v),
               dw = max_abs_diff(never.w, always.w);
  printf("[ measured ] %ld sorts: max |dx| = %.3e m, |dv| = %.3e m/s, |dw| = %.3e rad/s\n",
         always.sorts, dx, dv, dw);
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dv, 1e-9);
  EXPECT_LT(dw, 1e-6);
  EXPECT_NEAR(never.ke, always.ke, 1e-10 * never.ke);
}
