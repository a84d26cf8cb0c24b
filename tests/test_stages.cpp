// Stage logic: wall ramp, per-stage contact tables, trimming, eq. (6) on a hand-built
// configuration, and the pack round trip through a running Simulation.
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "kernels/spatial_sort.hpp"
#include "scene/pack_io.hpp"
#include "setup/mixing_rules.hpp"
#include "setup/simulation_config.hpp"
#include "setup/stage_physics.hpp"
#include "setup/state_pack.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <random>
#include <vector>

namespace {

using namespace rolldem;

scene::Material glass() {
  return validation::glass_material("glass", 0.75, 30, 30, scene::RollingModel::Cdt);
}

scene::Wall wall(const std::string& name, scene::Vec3d point, scene::Vec3d normal) {
  return validation::plane_wall(name, point, normal, "glass");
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
  for (int k = 0; k < n; ++k)
    sum += ramp_factor((k + 0.5) * t_end / n, T) * t_end / n;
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
  EXPECT_EQ(t.at(0, 0).rolling, RollingModel::None); // psi = 0 means no rolling code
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

// Field f's value at particle i, component c: distinct, and exact in any value type a field
// may have (int, float, double: below 2^24).
template <class T>
T field_tag(int i, int f, int c) {
  return static_cast<T>(64 * (64 * i + f) + c + 1);
}
template <class HostView>
void put_tags(const HostView& h, int f) {
  static_assert(HostView::rank == 1 || HostView::rank == 2, "particle fields: rank 1 or 2");
  using T = typename HostView::non_const_value_type;
  for (int i = 0; i < static_cast<int>(h.extent(0)); ++i)
    for (int c = 0; c < static_cast<int>(h.extent(1)); ++c) {
      if constexpr (HostView::rank == 1)
        h(i) = field_tag<T>(i, f, 0);
      else
        h(i, c) = field_tag<T>(i, f, c);
    }
}
// Rows k of h whose values are not those of particle from[k].
template <class HostView>
int wrong_rows(const HostView& h, int f, const std::vector<int>& from) {
  using T = typename HostView::non_const_value_type;
  int wrong = 0;
  for (int k = 0; k < static_cast<int>(h.extent(0)); ++k) {
    bool ok = true;
    for (int c = 0; c < static_cast<int>(h.extent(1)); ++c) {
      if constexpr (HostView::rank == 1)
        ok &= h(k) == field_tag<T>(from[k], f, 0);
      else
        ok &= h(k, c) == field_tag<T>(from[k], f, c);
    }
    wrong += !ok;
  }
  return wrong;
}

template <class Space>
struct Stages : ::testing::Test {};
TYPED_TEST_SUITE(Stages, rolldem::test::Backends, BackendNames);

// Three spheres pressed against a wall with normal -x at x = 0.2 by known overlaps: the loads,
// h_c and P of eq. (6) follow from Hertz's law by hand.
TYPED_TEST(Stages, WallPressureOfHandBuiltContacts) {
  scene::Scene s = base_scene();
  s.materials[0].restitution = 1; // no damping: forces are exactly elastic
  s.walls.push_back(wall("gamma", {0.2, 0, 0}, {-1, 0, 0}));
  const double r = 0.001;
  const double overlaps[3] = {1e-6, 2e-6, 0.5e-6};
  const double heights[3] = {0.01, 0.05, 0.03};
  for (int k = 0; k < 3; ++k)
    s.particles.push_back({"p" + std::to_string(k),
                           r,
                           {0.2 - r + overlaps[k], 0.005, heights[k]},
                           {0, 0, 0},
                           {0, 0, 0},
                           "glass"});
  s.particles.push_back({"free", r, {0.1, 0.005, 0.08}, {0, 0, 0}, {0, 0, 0}, "glass"});
  Simulation<TypeParam> sim(simulation_config(s));
  const auto loads = sim.wall_loads();
  ASSERT_EQ(loads.size(), 1u);
  const double e_star = 1 / (2 * (1 - 0.25 * 0.25) / 3e9);
  double fx = 0;
  for (double d : overlaps)
    fx += 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5);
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
    const double z = 0.05 + 0.0025 * k; // straddles h; one centre exactly at h (kept)
    s.particles.push_back(
        {"q" + std::to_string(k), 0.001, {0.003 * (k % 5), 0.0, z}, {0, 0, 0}, {0, 0, 0}, "glass"});
    expected_kept += z <= h ? 1 : 0;
  }
  Simulation<TypeParam> sim(simulation_config(s));
  const int removed = sim.remove_above(h);
  EXPECT_EQ(removed, 40 - expected_kept);
  EXPECT_EQ(sim.n(), expected_kept);
  for (const auto& p : sim.snapshot())
    EXPECT_LE(p.position[2], h);
  // Names (ids) survive the compaction in order.
  const auto snap = scene_particles(sim.snapshot(), s);
  for (int k = 0; k < expected_kept; ++k)
    EXPECT_EQ(snap[k].name, "q" + std::to_string(k));
}

// The spatial sort and remove_above move particles with gather_particles over the field list:
// every field (whichever the list holds) must follow its particle, through the list's mirrors.
TYPED_TEST(Stages, EveryParticleFieldMovesWithItsParticle) {
  using Dev = Kokkos::Device<TypeParam, typename TypeParam::memory_space>;
  const int n = 40;
  ParticleViews<Dev> p(n);
  auto h = p.create_mirror_view();
  int n_fields = 0;
  for_each_particle_field(
      [&](const char* name, const auto& v, const auto& m) {
        EXPECT_EQ(v.extent(0), static_cast<size_t>(n)) << name;
        put_tags(m, n_fields++);
      },
      p, h);
  for_each_particle_field(
      [](const char*, const auto& v, const auto& m) { Kokkos::deep_copy(v, m); }, p, h);
  EXPECT_GE(n_fields, 12);

  std::vector<int> perm(n), keep; // a shuffle (sort); every third particle removed (trim)
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(12));
  for (int i = 0; i < n; ++i)
    if (i % 3 != 1)
      keep.push_back(i);
  for (const auto& rows : {perm, keep}) {
    Kokkos::View<int*, Dev> rv("rows", rows.size());
    auto rh = Kokkos::create_mirror_view(rv);
    for (size_t k = 0; k < rows.size(); ++k)
      rh(k) = rows[k];
    Kokkos::deep_copy(rv, rh);
    const auto q = gather_particles(p, rv, TypeParam(), "test_gather");
    ASSERT_EQ(q.n, static_cast<int>(rows.size()));
    auto qh = q.create_mirror_view();
    int f = 0;
    for_each_particle_field(
        [&](const char* name, const auto& v, const auto& m) {
          EXPECT_EQ(v.extent(0), rows.size()) << name;
          EXPECT_EQ(v.label(), std::string(name)) << "labels survive";
          Kokkos::deep_copy(m, v);
          EXPECT_EQ(wrong_rows(m, f++, rows), 0) << name << " did not follow its particle";
        },
        q, qh);
    EXPECT_EQ(f, n_fields);
  }
}

TYPED_TEST(Stages, PackRoundTripIsExact) {
  scene::Scene s = base_scene();
  s.simulation.gravity = {0, 0, -9.81};
  s.walls.push_back(wall("floor", {0, 0, 0}, {0, 0, 1}));
  for (int k = 0; k < 20; ++k)
    s.particles.push_back({"",
                           0.001 + 1e-5 * k,
                           {0.0025 * k, 0.0, 0.0015 + 0.0001 * k},
                           {0.01 * k, 0, 0},
                           {0, 0.3 * k, 0},
                           "glass"});
  Simulation<TypeParam> sim(simulation_config(s));
  for (int k = 0; k < 200; ++k)
    sim.step();
  scene::Pack pack;
  pack.scene_name = "test";
  pack.time = sim.time();
  pack.particles = scene_particles(sim.snapshot(), s);
  const auto path = (std::filesystem::temp_directory_path() /
                     ("rolldem_pack_" + std::string(TypeParam::name()) + ".csv"))
                        .string();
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

} // namespace
