// Stage logic: wall ramp, per-stage contact tables, trimming, eq. (6) on a hand-built
// configuration, and the pack round trip through a running Simulation.
#include "setup/mixing_rules.hpp"
#include "setup/simulation_config.hpp"
#include "setup/state_pack.hpp"
#include "setup/stage_physics.hpp"
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "scene/pack_io.hpp"
#include "scene_builders.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace {

using namespace rolldem;

scene::Material glass() {
  return test::glass_material("glass", 0.75, 30, 30, scene::RollingModel::Cdt);
}

scene::Wall wall(const std::string& name, scene::Vec3d point, scene::Vec3d normal) {
  return test::plane_wall(name, point, normal, "glass");
}

scene::Scene base_scene() {
  scene::Scene s;
  s.name = "test";
  s.source = "test";
  s.simulation.duration = 1;
  s.simulation.gravity = {0, 0, 0};
  s.output.every = 1;
  s.materials = {glass()};
  return s;
}

TEST(Ramp, FactorAndDistanceAreConsistent) {
  const double T = 0.01;
  EXPECT_EQ(ramp_factor(0, T), 0);
  EXPECT_DOUBLE_EQ(ramp_factor(T / 2, T), 0.5);
  EXPECT_EQ(ramp_factor(2 * T, T), 1);
  EXPECT_EQ(ramp_factor(0.1, 0), 1);
  // The distance is the integral of the factor: compare with a fine midpoint sum.
  double sum = 0;
  const int n = 100000;
  const double t_end = 3 * T;
  for (int k = 0; k < n; ++k) sum += ramp_factor((k + 0.5) * t_end / n, T) * t_end / n;
  EXPECT_NEAR(ramp_distance(t_end, T), sum, 1e-12);
  EXPECT_NEAR(ramp_distance(t_end, T), t_end - T / 2, 1e-15);
  for (double d : {1e-6, 0.001, 0.004, 0.02}) {
    const double t = ramp_time_for_distance(d, 0.05, T);
    EXPECT_NEAR(0.05 * ramp_distance(t, T), d, 1e-12 * std::max(1.0, d));
  }
}

TEST(StageTable, OverridesFrictionlessAndModulusScale) {
  scene::Scene s = base_scene();
  scene::Stage st;
  st.materials.push_back({"glass", 10.0, 0.0, std::nullopt, std::nullopt});
  ContactTable t = stage_contact_table(s, st);
  EXPECT_NEAR(t.at(0, 0).mu, std::tan(10 * M_PI / 180), 1e-15);
  EXPECT_EQ(t.at(0, 0).mu_r, 0);
  EXPECT_EQ(t.at(0, 0).rolling, RollingModel::None);  // psi = 0 means no rolling code
  scene::Stage soft;
  soft.frictionless = true;
  soft.modulus_scale = 0.01;
  ContactTable u = stage_contact_table(s, soft);
  const ContactTable full = build_contact_table(s);
  EXPECT_EQ(u.at(0, 0).mu, 0);
  EXPECT_EQ(u.at(0, 0).mu_r, 0);
  EXPECT_NEAR(u.at(0, 0).e_star, 0.01 * full.at(0, 0).e_star, 1e-9 * full.at(0, 0).e_star);
  EXPECT_FALSE(features_of(u).friction);
  EXPECT_FALSE(features_of(u).cdt);
  // dt follows the softer modulus: Rayleigh time ~ 1/sqrt(E).
  s.particles.push_back({"", 0.001, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, "glass"});
  EXPECT_NEAR(stage_dt(s, soft) / stage_dt(s, scene::Stage{}), 10.0, 1e-9);
  scene::Stage bad;
  bad.materials.push_back({"steel", 1.0, std::nullopt, std::nullopt, std::nullopt});
  EXPECT_THROW(stage_contact_table(s, bad), scene::SceneError);
}

TEST(StageList, ImplicitStageAndPackBranch) {
  scene::Scene s = base_scene();
  s.simulation.duration = 0.25;
  auto st = effective_stages(s);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].duration, 0.25);
  EXPECT_EQ(last_pack_stage(st), -1);
  std::vector<scene::Stage> list(3);
  list[1].save_pack = "pack.csv";
  EXPECT_EQ(last_pack_stage(list), 1);
}

template <class Space>
struct Stages : ::testing::Test {};
TYPED_TEST_SUITE(Stages, rolldem::test::Backends, BackendNames);

// Three spheres pressed against a wall with normal -x at x = 0.2 by known overlaps: the loads,
// h_c and P of eq. (6) follow from Hertz's law by hand.
TYPED_TEST(Stages, WallPressureOfHandBuiltContacts) {
  scene::Scene s = base_scene();
  s.materials[0].restitution = 1;  // no damping: forces are exactly elastic
  s.walls.push_back(wall("gamma", {0.2, 0, 0}, {-1, 0, 0}));
  const double r = 0.001;
  const double overlaps[3] = {1e-6, 2e-6, 0.5e-6};
  const double heights[3] = {0.01, 0.05, 0.03};
  for (int k = 0; k < 3; ++k)
    s.particles.push_back(
        {"p" + std::to_string(k), r, {0.2 - r + overlaps[k], 0.005, heights[k]}, {0, 0, 0}, {0, 0, 0}, "glass"});
  s.particles.push_back({"free", r, {0.1, 0.005, 0.08}, {0, 0, 0}, {0, 0, 0}, "glass"});
  Simulation<TypeParam> sim(simulation_config(s));
  const auto loads = sim.wall_loads();
  ASSERT_EQ(loads.size(), 1u);
  const double e_star = 1 / (2 * (1 - 0.25 * 0.25) / 3e9);
  double fx = 0;
  for (double d : overlaps) fx += 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5);
  // Overlaps come from positions near x = 0.2 m rounded to ~4e-17 m: ~1e-10 relative in
  // delta^{3/2} for delta ~ 1e-6 m, hence the 1e-9 relative tolerance.
  EXPECT_EQ(loads[0].contacts, 3);
  EXPECT_NEAR(loads[0].force.x, fx, 1e-9 * fx);
  EXPECT_NEAR(loads[0].force.y, 0, 1e-20);
  EXPECT_NEAR(loads[0].max_contact_z, 0.05, 1e-15);
  EXPECT_NEAR(wall_pressure(loads[0], {-1, 0, 0}), fx / 0.05, 1e-9 * fx / 0.05);
}

TYPED_TEST(Stages, RemoveAboveTrimsExactlyTheParticlesAboveH) {
  scene::Scene s = base_scene();
  const double h = 0.1;
  int expected_kept = 0;
  for (int k = 0; k < 40; ++k) {
    const double z = 0.05 + 0.0025 * k;  // straddles h; one centre exactly at h (kept)
    s.particles.push_back({"q" + std::to_string(k), 0.001, {0.003 * (k % 5), 0.0, z}, {0, 0, 0}, {0, 0, 0}, "glass"});
    expected_kept += z <= h ? 1 : 0;
  }
  Simulation<TypeParam> sim(simulation_config(s));
  const int removed = sim.remove_above(h);
  EXPECT_EQ(removed, 40 - expected_kept);
  EXPECT_EQ(sim.n(), expected_kept);
  for (const auto& p : sim.snapshot()) EXPECT_LE(p.position[2], h);
  // Names (ids) survive the compaction in order.
  const auto snap = scene_particles(sim.snapshot(), s);
  for (int k = 0; k < expected_kept; ++k) EXPECT_EQ(snap[k].name, "q" + std::to_string(k));
}

TYPED_TEST(Stages, PackRoundTripIsExact) {
  scene::Scene s = base_scene();
  s.simulation.gravity = {0, 0, -9.81};
  s.walls.push_back(wall("floor", {0, 0, 0}, {0, 0, 1}));
  for (int k = 0; k < 20; ++k)
    s.particles.push_back({"", 0.001 + 1e-5 * k, {0.0025 * k, 0.0, 0.0015 + 0.0001 * k}, {0.01 * k, 0, 0}, {0, 0.3 * k, 0}, "glass"});
  Simulation<TypeParam> sim(simulation_config(s));
  for (int k = 0; k < 200; ++k) sim.step();
  scene::Pack pack;
  pack.scene_name = "test";
  pack.time = sim.time();
  pack.particles = scene_particles(sim.snapshot(), s);
  const auto path = (std::filesystem::temp_directory_path() /
                     ("rolldem_pack_" + std::string(TypeParam::name()) + ".csv")).string();
  scene::write_pack(path, pack);
  const scene::Pack back = scene::read_pack(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.particles.size(), pack.particles.size());
  EXPECT_EQ(back.time, pack.time);
  for (size_t i = 0; i < back.particles.size(); ++i) {
    const auto& a = pack.particles[i];
    const auto& b = back.particles[i];
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.material, b.material);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(a.position[d], b.position[d]);
      EXPECT_EQ(a.velocity[d], b.velocity[d]);
      EXPECT_EQ(a.angular_velocity[d], b.angular_velocity[d]);
    }
  }
}

}  // namespace
