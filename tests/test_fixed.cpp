// Fixed particles ([[groups]] with fixed = true; LAMMPS's fix freeze) through Simulation, on
// every backend: a square of four touching fixed spheres holds a fifth one dropped into its
// hollow. The fixed ones keep their positions bit for bit and stay at rest; the free one comes
// to rest at the hollow's height (the neighbours feel the fixed spheres, as walls of infinite
// mass); the list has no slot between two fixed spheres although they touch; the fixed spheres
// press into a floor but meet no wall (no infinite inertia in the wall law); the energies and
// the watchdog stay finite.
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "kernels/watchdog.hpp"
#include "scene/read_groups.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <cstring>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation;

template <class T>
class Fixed : public ::testing::Test {};
TYPED_TEST_SUITE(Fixed, rolldem::test::Backends, BackendNames);

template <class View>
auto host(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

} // namespace

TYPED_TEST(Fixed, FixedSquareHoldsASphereInItsHollow) {
  const double r = 1e-3;
  scene::Scene s = empty_scene(
      {glass_material("base", 0.5, 30, 0), glass_material("g", 0.5, 30, 0)}, {0, 0, -9.81});
  for (double x : {-r, r})
    for (double y : {-r, r})
      s.particles.push_back(ball(r, {x, y, 0}, {0.1, 0, 0}, "base")); // held at rest anyway
  s.particles.push_back(ball(r, {0, 0, 1.6 * r}, {0, 0, 0}, "g"));
  // A rough floor the fixed spheres press into (a base lying on a plane): they meet no wall.
  s.walls = {plane_wall("floor", {0, 0, -0.995 * r}, {0, 0, 1}, "base")};
  scene::Group g;
  g.name = "base";
  g.material = "base";
  g.fixed = true;
  s.groups = {g};
  Simulation<TypeParam> sim(simulation_config(s));
  ASSERT_TRUE(sim.any_fixed());
  sim.set_damping_rate(200); // settles in a few thousand steps
  const auto x0 = host(sim.particles().x);
  std::vector<double> start(4 * 3);
  {
    const auto at = sim.index_of_ids();
    for (int id = 0; id < 4; ++id)
      for (int d = 0; d < 3; ++d)
        start[3 * id + d] = x0(at[id], d);
  }
  for (int step = 0; step < 20000; ++step) {
    sim.step();
    if (step % 500 != 0)
      continue;
    const auto at = sim.index_of_ids();
    const auto x = host(sim.particles().x), v = host(sim.particles().v);
    const auto w = host(sim.particles().omega);
    for (int id = 0; id < 4; ++id)
      for (int d = 0; d < 3; ++d) {
        ASSERT_EQ(std::memcmp(&x(at[id], d), &start[3 * id + d], sizeof(double)), 0)
            << "fixed sphere " << id << " moved at step " << step;
        ASSERT_EQ(v(at[id], d), 0.0) << "fixed sphere " << id << " at step " << step;
        ASSERT_EQ(w(at[id], d), 0.0);
      }
  }
  sim.step(true); // a recording step: wall loads and the energies, all finite
  EXPECT_TRUE(std::isfinite(sim.kinetic_energy()));
  EXPECT_EQ(sim.wall_loads()[0].contacts, 0) << "a fixed sphere met the wall";
  Watchdog<TypeParam> dog(sim);
  EXPECT_FALSE(dog.check(sim).has_value()) << "the watchdog refused the state";
  const auto at = sim.index_of_ids();
  const auto x = host(sim.particles().x), v = host(sim.particles().v);
  const auto f = host(sim.particles().force);
  const double rest = std::sqrt(2.0) * r; // four contacts of equal spheres
  printf("[ measured ] sphere in the fixed hollow: z = %.6e m (geometric %.6e), |v| = %.2e m/s\n",
         x(at[4], 2), rest, std::fabs(v(at[4], 2)));
  EXPECT_NEAR(x(at[4], 2), rest, 0.01 * r); // resting on the fixed spheres, not fallen through
  EXPECT_LT(x(at[4], 2), rest);             // a small Hertz overlap, pressed by its weight
  EXPECT_NEAR(x(at[4], 0), 0, 1e-9);
  EXPECT_LT(std::fabs(v(at[4], 2)), 1e-6);
  EXPECT_LT(std::fabs(f(at[4], 2)), 1e-3 * 9.81 * 2500 * 4.0 / 3 * M_PI * r * r * r)
      << "the contacts carry its weight";
  // The list: slots only between the free sphere and the fixed ones, though the fixed touch.
  const auto& nb = sim.neighbors().cur;
  const auto off = host(nb.offset), cnt = host(nb.count), idx = host(nb.neighbors);
  const auto id = host(sim.particles().id);
  int slots = 0;
  for (int i = 0; i < sim.n(); ++i)
    for (int k = off(i); k < off(i) + cnt(i); ++k) {
      ++slots;
      EXPECT_TRUE(id(i) == 4 || id(idx(k)) == 4) << "a slot between two fixed spheres";
    }
  EXPECT_EQ(slots, 4);
}

TEST(FixedGroups, SelectorsPickTheMembers) {
  scene::Group by_material{"base", "base", std::nullopt, std::nullopt, true};
  scene::Group by_region{"low", "", scene::Vec3d{-1, -1, -1}, scene::Vec3d{1, 1, 0}, true};
  scene::Group both{"low_base", "base", scene::Vec3d{-1, -1, -1}, scene::Vec3d{1, 1, 0}, true};
  const scene::Particle a = ball(0.1, {0, 0, -0.5}, {0, 0, 0}, "base");
  const scene::Particle b = ball(0.1, {0, 0, 0.5}, {0, 0, 0}, "base");
  const scene::Particle c = ball(0.1, {0, 0, -0.5}, {0, 0, 0}, "g");
  EXPECT_TRUE(scene::in_group(by_material, a));
  EXPECT_TRUE(scene::in_group(by_material, b));
  EXPECT_FALSE(scene::in_group(by_material, c));
  EXPECT_TRUE(scene::in_group(by_region, a));
  EXPECT_FALSE(scene::in_group(by_region, b));
  EXPECT_TRUE(scene::in_group(by_region, c));
  EXPECT_TRUE(scene::in_group(both, a));
  EXPECT_FALSE(scene::in_group(both, b));
  EXPECT_FALSE(scene::in_group(both, c));
}
