// Checkpoints: a simulation loaded from a checkpoint continues bit for bit as the one that
// wrote it, on every backend (OpenMP included: rows are summed in a fixed order, so a run is
// deterministic for a given thread count), and a checkpoint of another backend reads the same.
// Broken checkpoints are errors that leave the simulation as it was.
#include "backends.hpp"
#include "kernels/checkpoint.hpp"
#include "kernels/simulation.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rolldem;

// The falling box with a wall pushed inward and background damping: every history (sliding,
// EPSD and CDT rolling, wall springs), moving walls, damping and neighbour rebuilds are in play.
scene::Scene pushed_box() {
  scene::Scene s = validation::falling_box();
  s.walls[2].velocity = {-0.2, 0, 0}; // "right"
  return s;
}

// 400 spheres (CDT, friction 30 deg, psi 30 deg) dropped into a 20 x 20 mm box: after 3,000
// steps most of them touch, so most list slots hold a history.
scene::Scene dropped_pile() {
  auto s = validation::pack_scene(scene::RollingModel::Cdt, 0.2, 0);
  const scene::Vec3d lo{0, 0, 0}, hi{0.02, 0.02, 0.04};
  s.walls = validation::box_walls(lo, hi, "glass", false);
  s.particles = validation::cloud(400, 1.5e-3, 2.5e-3, lo, hi, "glass", 7);
  return s;
}

template <class Space>
void advance(Simulation<Space>& sim, int steps) {
  for (int k = 0; k < steps; ++k)
    sim.step((sim.steps() + 1) % 25 == 0);
}

// A field's stored bytes (name, extents, row-major data): equal strings = bitwise equal.
template <class T>
std::string stored(const T& value) {
  std::ostringstream out;
  checkpoint::Writer w(out);
  w("f", value);
  return out.str();
}
template <class T, class U>
bool same(const T& a, const U& b) {
  return stored(a) == stored(b);
}

// Row i's neighbours and their histories (CSR: slots offset(i) .. offset(i) + count(i)); the
// slots beyond the last row are never read and hold whatever the previous list left there.
template <class Space>
std::vector<double> active_slots(const Simulation<Space>& sim) {
  const auto& nb = sim.neighbors().cur;
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.offset);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.count);
  auto idx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.neighbors);
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.shear);
  auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.spring);
  std::vector<double> out;
  for (int i = 0; i < sim.n(); ++i) {
    out.push_back(cnt(i));
    for (int k = off(i); k < off(i) + cnt(i); ++k) {
      out.push_back(idx(k));
      for (int d = 0; d < 3; ++d) {
        out.push_back(sh(k, d));
        if (sp.extent(0) > 0)
          out.push_back(sp(k, d));
      }
    }
  }
  return out;
}

template <class SpaceA, class SpaceB>
void expect_same_state(const Simulation<SpaceA>& a, const Simulation<SpaceB>& b) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  ASSERT_EQ(a.n(), b.n());
  for_each_particle_field(
      [](const char* name, const auto& f, const auto& g) { EXPECT_TRUE(same(f, g)) << name; }, p,
      q);
  EXPECT_TRUE(active_slots(a) == active_slots(b)) << "neighbour rows and their histories";
  EXPECT_TRUE(same(a.neighbors().x_build, b.neighbors().x_build)) << "x_build";
  EXPECT_EQ(a.neighbors().builds, b.neighbors().builds);
  EXPECT_EQ(a.sorts(), b.sorts());
  EXPECT_EQ(a.neighbors().skin, b.neighbors().skin);
  ASSERT_EQ(a.walls().n, b.walls().n);
  for (int w = 0; w < a.walls().n; ++w) {
    EXPECT_TRUE(same(a.walls().w[w].point, b.walls().w[w].point)) << "wall " << w;
    EXPECT_TRUE(same(a.walls().w[w].velocity, b.walls().w[w].velocity)) << "wall " << w;
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.dt(), b.dt());
  EXPECT_EQ(a.kernel_name(), b.kernel_name());
  const auto la = a.wall_loads(), lb = b.wall_loads();
  ASSERT_EQ(la.size(), lb.size());
  for (size_t w = 0; w < la.size(); ++w) {
    EXPECT_TRUE(same(la[w].force, lb[w].force)) << "wall " << w;
    EXPECT_EQ(la[w].max_contact_z, lb[w].max_contact_z) << "wall " << w;
    EXPECT_EQ(la[w].contacts, lb[w].contacts) << "wall " << w;
  }
}

// Every particle field, per id (whatever the rows' order).
template <class Space>
std::map<std::string, std::vector<double>> fields_by_id(const Simulation<Space>& sim) {
  std::map<std::string, std::vector<double>> out;
  const std::vector<int> index = sim.index_of_ids();
  for_each_particle_field(
      [&](const char* name, const auto& v) {
        const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
        auto& o = out[name];
        for (const int i : index) {
          if (i < 0)
            continue;
          if constexpr (std::decay_t<decltype(h)>::rank == 1)
            o.push_back(h(i));
          else
            for (size_t d = 0; d < h.extent(1); ++d)
              o.push_back(h(i, d));
        }
      },
      sim.particles());
  return out;
}

// Every nonzero contact history, by the pair's ids, seen from the lower id.
template <class Space>
std::map<std::pair<int, int>, std::vector<double>> histories_by_ids(const Simulation<Space>& sim) {
  const auto& nb = sim.neighbors().cur;
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.offset);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.count);
  auto idx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.neighbors);
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.shear);
  auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.spring);
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().id);
  std::map<std::pair<int, int>, std::vector<double>> out;
  for (int i = 0; i < sim.n(); ++i)
    for (int k = off(i); k < off(i) + cnt(i); ++k) {
      const int a = id(i), b = id(idx(k));
      const double sign = a < b ? 1 : -1;
      std::vector<double> v;
      bool nonzero = false;
      for (int d = 0; d < 3; ++d) {
        v.push_back(sign * sh(k, d));
        if (sp.extent(0) > 0)
          v.push_back(sign * sp(k, d));
      }
      for (double x : v)
        nonzero |= x != 0;
      if (nonzero)
        out[{std::min(a, b), std::max(a, b)}] = v;
    }
  return out;
}

template <class T>
class Checkpoint : public ::testing::Test {};
TYPED_TEST_SUITE(Checkpoint, rolldem::test::Backends, BackendNames);

} // namespace

TYPED_TEST(Checkpoint, LoadedSimulationContinuesBitForBit) {
  const scene::Scene s = pushed_box();
  const int n_steps = 600, m_steps = 600; // the list is rebuilt in both parts
  Simulation<TypeParam> a(simulation_config(s));
  a.set_damping_rate(2.0);
  a.set_sort_interval(150); // spatial sorts (renumbering, history moved) on both sides
  advance(a, n_steps);
  std::stringstream ckpt;
  a.write_checkpoint(ckpt);
  const long builds_at_checkpoint = a.neighbors().builds;
  const long sorts_at_checkpoint = a.sorts();
  advance(a, m_steps);

  Simulation<TypeParam> b(simulation_config(s)); // fresh: no damping, wall at rest, t = 0
  b.read_checkpoint(ckpt);
  EXPECT_EQ(b.steps(), n_steps);
  EXPECT_EQ(b.neighbors().builds, builds_at_checkpoint);
  advance(b, m_steps);
  expect_same_state(a, b);

  // The comparison is not vacuous: the run moved on, rebuilt its list and carried histories.
  EXPECT_GT(a.neighbors().builds, builds_at_checkpoint);
  EXPECT_GT(a.sorts(), sorts_at_checkpoint);
  printf(
      "[ measured ] %ld neighbour builds and %ld sorts before the checkpoint, %ld and %ld after\n",
      builds_at_checkpoint, sorts_at_checkpoint, a.neighbors().builds - builds_at_checkpoint,
      a.sorts() - sorts_at_checkpoint);
  Simulation<TypeParam> fresh(simulation_config(s));
  EXPECT_FALSE(same(a.particles().x, fresh.particles().x));
  const auto slots = active_slots(a);
  int nonzero_history = 0;
  for (double v : slots)
    nonzero_history += v != 0;
  EXPECT_GT(nonzero_history, 100);
}

TYPED_TEST(Checkpoint, BrokenCheckpointsAreErrorsAndChangeNothing) {
  const scene::Scene s = pushed_box();
  Simulation<TypeParam> a(simulation_config(s));
  advance(a, 50);
  std::stringstream ckpt;
  a.write_checkpoint(ckpt);
  const std::string bytes = ckpt.str();

  Simulation<TypeParam> b(simulation_config(s));
  const std::string before = stored(b.particles().x);
  for (const size_t cut : {size_t(0), size_t(10), bytes.size() / 2, bytes.size() - 1}) {
    std::istringstream truncated(bytes.substr(0, cut));
    EXPECT_THROW(b.read_checkpoint(truncated), checkpoint::Error) << "cut at " << cut;
  }
  std::string wrong_magic = bytes;
  wrong_magic[9] ^= 1;
  std::istringstream bad(wrong_magic);
  EXPECT_THROW(b.read_checkpoint(bad), checkpoint::Error);
  EXPECT_EQ(b.steps(), 0);
  EXPECT_TRUE(stored(b.particles().x) == before);

  // A checkpoint of another scene (one particle fewer) is refused with the sizes named.
  scene::Scene other = s;
  other.particles.pop_back();
  Simulation<TypeParam> c(simulation_config(other));
  std::istringstream in(bytes);
  try {
    c.read_checkpoint(in);
    ADD_FAILURE() << "a checkpoint of another scene was accepted";
  } catch (const checkpoint::Error& e) {
    EXPECT_NE(std::string(e.what()).find("324 particles"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.n(), static_cast<int>(other.particles.size()));
}

// A stage that changed the contact table before the checkpoint (the retaining wall's push
// switches friction on): the loaded simulation runs with the checkpoint's table, not with the
// one the scene started from.
TYPED_TEST(Checkpoint, ContactTableOfTheCheckpointIsTheOneUsed) {
  const scene::Scene s = pushed_box();
  Simulation<TypeParam> a(simulation_config(s));
  advance(a, 200);
  ContactTable table = a.contact_table();
  for (auto& pp : table.pairs) {
    pp.mu *= 0.5;
    pp.mu_r *= 2;
  }
  a.set_contact_table(table);
  advance(a, 100);
  std::stringstream ckpt;
  a.write_checkpoint(ckpt);
  advance(a, 300);
  Simulation<TypeParam> b(simulation_config(s));
  b.read_checkpoint(ckpt);
  advance(b, 300);
  expect_same_state(a, b);
}

// The whole form (what a run on several ranks writes, docs/mpi.md), read on one rank: the state
// at the checkpoint bit for bit (every particle field by id, every contact history by its pair
// of ids), the list built afresh; then the run goes on within round-off of the one that wrote it
// (its list's rows, and so its force sums, are in another order).
TYPED_TEST(Checkpoint, WholeFormRestoresTheStateAndContinues) {
  const scene::Scene s = dropped_pile();
  Simulation<TypeParam> a(simulation_config(s));
  a.set_sort_interval(150);
  advance(a, 8000);
  std::stringstream ckpt;
  a.write_whole_checkpoint(ckpt);
  const auto fields = fields_by_id(a);
  const auto histories = histories_by_ids(a);
  const auto loads = a.wall_loads();

  Simulation<TypeParam> b(simulation_config(s));
  b.read_checkpoint(ckpt);
  EXPECT_EQ(b.steps(), 8000);
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.kernel_name(), a.kernel_name());
  EXPECT_TRUE(fields_by_id(b) == fields) << "particle fields by id";
  EXPECT_TRUE(histories_by_ids(b) == histories) << "contact histories by pair";
  EXPECT_GT(histories.size(), 50u);
  const auto lb = b.wall_loads();
  for (size_t w = 0; w < loads.size(); ++w) {
    EXPECT_EQ(lb[w].contacts, loads[w].contacts);
    const double got[3] = {lb[w].force.x, lb[w].force.y, lb[w].force.z};
    const double want[3] = {loads[w].force.x, loads[w].force.y, loads[w].force.z};
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(got[d], want[d], 1e-12 * (1 + std::abs(want[d])));
  }

  advance(a, 300);
  advance(b, 300);
  const auto xa = fields_by_id(a)["x"], xb = fields_by_id(b)["x"];
  const auto x0 = fields.at("x");
  double diff = 0, moved = 0;
  for (size_t k = 0; k < xa.size(); ++k) {
    diff = std::max(diff, std::abs(xa[k] - xb[k]));
    moved = std::max(moved, std::abs(xa[k] - x0[k]));
  }
  double r_min = 1e300;
  for (const auto& q : s.particles)
    r_min = std::min(r_min, q.radius);
  EXPECT_LT(diff, 1e-9 * r_min) << "positions 300 steps after the resume";
  EXPECT_GT(moved, 1e-3 * r_min) << "the comparison is not vacuous";
  printf("[ measured ] whole form: 300 steps after the resume, |dx| %.2e of r_min (moved %.2e)\n",
         diff / r_min, moved / r_min);
}

// The stored form is row-major whatever the backend: a checkpoint written on OpenMP continues
// on Serial as it would have on OpenMP (the two agree bit for bit, test_backends_agree).
TEST(CheckpointAcrossBackends, OpenMPCheckpointContinuesOnSerial) {
#ifdef KOKKOS_ENABLE_OPENMP
  const scene::Scene s = pushed_box();
  Simulation<Kokkos::OpenMP> a(simulation_config(s));
  advance(a, 500);
  std::stringstream ckpt;
  a.write_checkpoint(ckpt);
  advance(a, 500);
  Simulation<Kokkos::Serial> b(simulation_config(s));
  b.read_checkpoint(ckpt);
  advance(b, 500);
  expect_same_state(a, b);
#else
  GTEST_SKIP() << "OpenMP is not enabled in this Kokkos";
#endif
}
