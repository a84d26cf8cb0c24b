// Simulations decomposed over MPI ranks against the same simulation on one rank (under
// `mpirun -np N`, tests/test_mpi_simulation.sh). Every rank builds the scene, rank 0 also runs it
// whole without a link (the reference); all ranks run it decomposed (parallel/sub_domain_run.hpp)
// for the same steps. Checked:
// - after every list build (each one migrates): the particle count and the total mass are the
//   initial ones, every id is owned by exactly one rank, each on the rank whose sub-domain holds
//   its centre;
// - every pair across ranks is held by exactly its two particles' owners, and the two copies of
//   its tangential and rolling springs are equal bit for bit (both ranks evaluate it in one
//   orientation, lower id first; both store it so);
// - at the end, every particle's position, velocity and spin against the reference, the wall
//   loads and the kinetic energy: within round-off (the sums over a particle's contacts run in
//   another order than on one rank), bounds printed and checked.
// Prints one line per check; exit 0 when every rank passed, 1 otherwise. With --ulp, rank 0 also
// runs the reference with one coordinate of particle 0 moved by one ulp and prints how far that
// run drifts from the reference: the scene's own sensitivity to round-off, to compare with.
// At the end it writes a checkpoint on the N ranks and reads it back on one rank and on N
// (tests/test_mpi_simulation.sh says what is checked). --no-reference skips the one-rank run.
//   mpi_simulation box|pile|periodic STEPS [--grid NX NY NZ] [--skin FRACTION] [--ulp]
//   [--no-reference]
#include "kernels/simulation.hpp"
#include "parallel/mpi_context.hpp"
#include "parallel/sub_domain_run.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace rolldem;

namespace {

using Exec = Kokkos::DefaultHostExecutionSpace;
using Sim = Simulation<Exec>;
using Run = parallel::SubDomainRun<Exec, DoublePrecision>;

scene::Scene make_scene(const std::string& name) {
  if (name == "box")
    return validation::falling_box(); // 324 spheres, CDT and EPSD, random velocities and spins
  // "pile": 1,500 spheres (CDT, friction 30 deg, psi 30 deg) dropped into a 40 x 20 mm box.
  auto s = validation::pack_scene(scene::RollingModel::Cdt, 0.2, 0);
  const scene::Vec3d lo{0, 0, 0}, hi{0.04, 0.02, 0.06};
  if (name == "periodic") {
    // The same pile periodic along x and y over a floor, thrown sideways: spheres wrap across
    // the faces (to the far rank, or to themselves with one rank along an axis) and touch there.
    s.walls = {validation::plane_wall("floor", lo, {0, 0, 1}, "glass")};
    s.particles = validation::cloud(1500, 1.5e-3, 2.5e-3, lo, hi, "glass", 7);
    validation::randomise_velocities(s.particles, 0.5, 9);
    for (auto& p : s.particles)
      p.velocity[0] += 0.5;
    s.simulation.periodic = {true, true, false};
    s.simulation.domain_min = scene::Vec3d{0, 0, -0.01};
    s.simulation.domain_max = scene::Vec3d{0.04, 0.02, 0.2};
    return s;
  }
  s.walls = validation::box_walls(lo, hi, "glass", false);
  s.particles = validation::cloud(1500, 1.5e-3, 2.5e-3, lo, hi, "glass", 7);
  return s;
}

struct Failures {
  int count = 0;
  void check(bool ok, const std::string& what) {
    if (!ok) {
      ++count;
      std::printf("FAILED: %s\n", what.c_str());
    }
  }
};

// Every pair with one ghost row: (lower id, higher id) -> shear and spring, as this rank holds it.
using PairKey = std::pair<int, int>;
std::vector<double> cross_pairs(const Sim& sim) {
  const auto& nl = sim.neighbors();
  const int owned = sim.n(), total = owned + sim.ghosts();
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.neighbors);
  auto shear = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  auto spring = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
  auto key = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.row_keys());
  const bool roll = spring.extent(0) == shear.extent(0);
  std::vector<double> rows;
  for (int i = 0; i < total; ++i)
    for (int s = off(i); s < off(i) + cnt(i); ++s) {
      const int j = nb(s);
      if ((i < owned) == (j < owned))
        continue; // both owned (ghost pairs are never listed)
      rows.push_back(key(i));
      rows.push_back(key(j));
      for (int d = 0; d < 3; ++d)
        rows.push_back(shear(s, d));
      for (int d = 0; d < 3; ++d)
        rows.push_back(roll ? spring(s, d) : 0.0);
    }
  return rows;
}

// Every slot's history, (lower id, higher id, shear[3], spring[3]) seen from the lower id, by the
// rows' global ids (`key`): this rank's pairs, cross-rank ones included.
template <class KeyView>
std::vector<double> every_pair(const Sim& sim, const KeyView& keys) {
  const auto& nl = sim.neighbors();
  const int rows = static_cast<int>(nl.cur.count.extent(0));
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.neighbors);
  auto shear = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  auto spring = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
  auto key = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), keys);
  const bool roll = spring.extent(0) == shear.extent(0);
  std::vector<double> out;
  for (int i = 0; i < rows; ++i)
    for (int s = off(i); s < off(i) + cnt(i); ++s) {
      const int a = key(i), b = key(nb(s));
      const double sign = a < b ? 1 : -1;
      std::vector<double> v;
      for (int d = 0; d < 3; ++d)
        v.push_back(sign * shear(s, d));
      for (int d = 0; d < 3; ++d)
        v.push_back(roll ? sign * spring(s, d) : 0.0);
      if (std::any_of(v.begin(), v.end(), [](double x) { return x != 0; })) {
        out.insert(out.end(),
                   {static_cast<double>(std::min(a, b)), static_cast<double>(std::max(a, b))});
        out.insert(out.end(), v.begin(), v.end());
      }
    }
  return out;
}

std::map<PairKey, std::vector<double>> pair_map(const std::vector<double>& rows) {
  std::map<PairKey, std::vector<double>> m;
  for (std::size_t r = 0; r < rows.size(); r += 8)
    m[{static_cast<int>(rows[r]), static_cast<int>(rows[r + 1])}] =
        std::vector<double>(rows.begin() + r + 2, rows.begin() + r + 8);
  return m;
}

// Positions, velocities and spins of two snapshots in id order: bitwise equal, or the largest
// position difference.
double position_gap(const std::vector<ParticleState>& a, const std::vector<ParticleState>& b,
                    bool& bitwise) {
  bitwise = a.size() == b.size();
  double dx = bitwise ? 0 : 1e300;
  for (std::size_t k = 0; bitwise && k < a.size(); ++k)
    for (int d = 0; d < 3; ++d) {
      dx = std::max(dx, std::abs(a[k].position[d] - b[k].position[d]));
      bitwise = bitwise && a[k].id == b[k].id && a[k].position[d] == b[k].position[d] &&
                a[k].velocity[d] == b[k].velocity[d] &&
                a[k].angular_velocity[d] == b[k].angular_velocity[d];
    }
  return dx;
}

} // namespace

int main(int argc, char** argv) {
  parallel::MpiSession mpi(argc, argv);
  Kokkos::ScopeGuard kokkos(argc, argv);
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: mpi_simulation box|pile|periodic STEPS [--grid NX NY NZ] [--skin F] "
                 "[--ulp] [--no-reference]\n");
    return 2;
  }
  const std::string name = argv[1];
  const int steps = std::atoi(argv[2]);
  std::optional<parallel::Int3> grid;
  double skin = -1, rebalance = 0;
  bool ulp = false, reference = true;
  for (int a = 3; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--grid") && a + 3 < argc) {
      grid = parallel::Int3{std::atoi(argv[a + 1]), std::atoi(argv[a + 2]), std::atoi(argv[a + 3])};
      a += 3;
    } else if (!std::strcmp(argv[a], "--skin") && a + 1 < argc) {
      skin = std::atof(argv[++a]);
    } else if (!std::strcmp(argv[a], "--ulp")) {
      ulp = true;
    } else if (!std::strcmp(argv[a], "--rebalance") && a + 1 < argc) {
      rebalance = std::atof(argv[++a]);
    } else if (!std::strcmp(argv[a], "--no-reference")) {
      reference = false; // past where the run is chaotic: invariants and the checkpoint only
    }
  }
  const scene::Scene s = make_scene(name);
  SimulationConfig config = simulation_config(s);
  if (skin > 0)
    config.skin_fraction = skin; // small: migrations every few steps
  parallel::MpiCommunicator comm;
  const int rank = comm.rank();
  Failures f;

  // The reference: the whole system on rank 0, no link.
  std::vector<ParticleState> ref;
  std::vector<WallLoad> ref_loads;
  double ref_ke = 0;
  if (rank == 0 && reference) {
    Sim whole(config);
    for (int k = 1; k <= steps; ++k)
      whole.step(k == steps);
    ref = whole.snapshot();
    ref_loads = whole.wall_loads();
    ref_ke = whole.kinetic_energy();
    if (ulp) {
      SimulationConfig nudged = config;
      auto& x0 = nudged.particles.position[0][0];
      x0 = std::nextafter(x0, 1e300);
      Sim other(nudged);
      for (int k = 1; k <= steps; ++k)
        other.step();
      double dx = 0, r_min = 1e300;
      const auto o = other.snapshot();
      for (std::size_t k = 0; k < o.size(); ++k) {
        r_min = std::min(r_min, ref[k].radius);
        for (int a = 0; a < 3; ++a)
          dx = std::max(dx, std::abs(o[k].position[a] - ref[k].position[a]));
      }
      std::printf("one rank, particle 0 moved by one ulp: max |dx| %.3g r_min\n", dx / r_min);
    }
  }

  parallel::Decomposition d;
  try {
    d = parallel::decompose(config, comm.size(), grid, config.skin_fraction);
  } catch (const parallel::DecompositionError& e) {
    if (rank == 0)
      std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  auto run = std::make_shared<Run>(comm, d);
  run->set_rebalance(rebalance);
  Sim sim(config, Exec(), run);
  const int n_all = config.particles.size();
  const double mass0 = sim.total_mass();
  if (rank == 0)
    std::printf("%s: %d particles, grid %s, %d steps, skin %.3g r_min\n", name.c_str(), n_all,
                parallel::grid_text(d.grid()).c_str(), steps, config.skin_fraction);
  long builds_seen = sim.neighbors().builds, checked_builds = 0, cross_checked = 0;
  auto check_build = [&]() {
    // Ownership: every id once, on the rank holding its centre.
    const long n_total = run->sum_over_ranks(static_cast<long>(sim.n()));
    f.check(n_total == n_all, "count " + std::to_string(n_total) + " != " + std::to_string(n_all));
    const double mass = sim.total_mass();
    f.check(std::abs(mass - mass0) <= 1e-12 * mass0, "total mass changed");
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().id);
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
    std::vector<double> mine;
    int misplaced = 0;
    for (int i = 0; i < sim.n(); ++i) {
      mine.push_back(id(i));
      misplaced += run->decomposition().owner({x(i, 0), x(i, 1), x(i, 2)}) != rank;
    }
    f.check(misplaced == 0, std::to_string(misplaced) + " particles outside their owner's box");
    const auto all = comm.all_rows(mine, 1);
    std::vector<int> seen(n_all, 0);
    for (double v : all)
      ++seen[static_cast<int>(v)];
    int wrong = 0;
    for (int c : seen)
      wrong += c != 1;
    f.check(wrong == 0, std::to_string(wrong) + " ids not owned exactly once");
    ++checked_builds;
  };
  auto check_cross_pairs = [&]() {
    const auto rows = comm.all_rows(cross_pairs(sim), 8);
    std::map<PairKey, std::vector<std::vector<double>>> copies;
    for (std::size_t r = 0; r < rows.size(); r += 8)
      copies[{static_cast<int>(rows[r]), static_cast<int>(rows[r + 1])}].emplace_back(
          rows.begin() + r + 2, rows.begin() + r + 8);
    int wrong_count = 0, differ = 0, oriented = 0;
    for (const auto& [k, v] : copies) {
      wrong_count += v.size() != 2;
      oriented += k.first > k.second;
      if (v.size() == 2)
        for (int c = 0; c < 6; ++c)
          differ += v[0][c] != v[1][c]; // bit for bit: no tolerance
    }
    f.check(wrong_count == 0, std::to_string(wrong_count) + " cross-rank pairs not held twice");
    f.check(oriented == 0, std::to_string(oriented) + " cross-rank pairs not lower id first");
    f.check(differ == 0, std::to_string(differ) + " history components differ between copies");
    cross_checked = static_cast<long>(copies.size());
  };
  check_build();
  long cross_max = 0;
  for (int k = 1; k <= steps; ++k) {
    sim.step(k == steps);
    if (sim.neighbors().builds != builds_seen) {
      builds_seen = sim.neighbors().builds;
      check_build();
    }
    if (k % 10 == 0 || k == steps) {
      check_cross_pairs();
      cross_max = std::max(cross_max, cross_checked);
    }
  }
  const auto got = sim.snapshot();
  const auto loads = sim.wall_loads();
  const double ke = sim.kinetic_energy();
  const long moved = run->sum_over_ranks(run->migrations());
  const auto load = run->loads(0);
  if (rank == 0) {
    for (std::size_t r = 0; r < load.size(); ++r)
      std::printf("rank %zu: owned %ld, ghosts %ld\n", r, load[r].owned, load[r].ghosts);
    std::printf("builds %ld (each checked), migrated %ld, cross-rank pairs up to %ld (each held "
                "twice, the copies bit for bit)\n",
                checked_builds, moved, cross_max);
    if (config.box.any()) {
      long wraps = 0;
      for (const auto& q : got)
        for (int a = 0; a < 3; ++a)
          wraps += std::abs(q.image[a]);
      std::printf("periodic: %ld face crossings counted in the image counters\n", wraps);
    }
    if (rebalance > 0) {
      long most = 0;
      for (const auto& l : load)
        most = std::max(most, l.owned);
      std::printf("rebalanced %ld times (above %.3g): the most loaded rank owns %.3f of the mean\n",
                  run->rebalances(), rebalance,
                  static_cast<double>(most) * static_cast<double>(load.size()) / n_all);
    }
  }
  if (rank == 0 && reference) {
    f.check(got.size() == ref.size(), "gathered snapshot size");
    double r_min = 1e300, v_max = 0, w_max = 0;
    for (const auto& q : ref) {
      r_min = std::min(r_min, q.radius);
      for (int a = 0; a < 3; ++a) {
        v_max = std::max(v_max, std::abs(q.velocity[a]));
        w_max = std::max(w_max, std::abs(q.angular_velocity[a]));
      }
    }
    double dx = 0, dv = 0, dw = 0;
    int id_mismatch = 0;
    for (std::size_t k = 0; k < std::min(got.size(), ref.size()); ++k) {
      id_mismatch += got[k].id != ref[k].id || got[k].radius != ref[k].radius ||
                     got[k].material != ref[k].material;
      for (int a = 0; a < 3; ++a) {
        // Unwrapped along a periodic axis (both wrap at their builds, which may differ).
        const double period = config.box.along(a) ? config.box.length[a] : 0;
        const double xg = got[k].position[a] + got[k].image[a] * period;
        const double xr = ref[k].position[a] + ref[k].image[a] * period;
        dx = std::max(dx, std::abs(xg - xr));
        dv = std::max(dv, std::abs(got[k].velocity[a] - ref[k].velocity[a]));
        dw = std::max(dw, std::abs(got[k].angular_velocity[a] - ref[k].angular_velocity[a]));
      }
    }
    f.check(id_mismatch == 0, "ids, radii or materials differ from the reference");
    // Round-off of a few hundred steps: 1e-9 of the smallest radius, 1e-6 of the largest speed.
    std::printf("against one rank: max |dx| %.3g r_min, |dv| %.3g v_max, |dw| %.3g w_max, "
                "KE %.3g relative\n",
                dx / r_min, dv / v_max, dw / w_max, std::abs(ke - ref_ke) / ref_ke);
    f.check(dx <= 1e-9 * r_min, "positions beyond round-off");
    f.check(dv <= 1e-6 * v_max && dw <= 1e-6 * w_max, "velocities beyond round-off");
    f.check(std::abs(ke - ref_ke) <= 1e-6 * ref_ke, "kinetic energy beyond round-off");
    double dload = 0, fscale = 0;
    for (std::size_t w = 0; w < loads.size(); ++w) {
      f.check(loads[w].contacts == ref_loads[w].contacts,
              "wall " + std::to_string(w) + " contacts");
      const double a[3] = {loads[w].force.x, loads[w].force.y, loads[w].force.z};
      const double b[3] = {ref_loads[w].force.x, ref_loads[w].force.y, ref_loads[w].force.z};
      for (int c = 0; c < 3; ++c) {
        dload = std::max(dload, std::abs(a[c] - b[c]));
        fscale = std::max(fscale, std::abs(b[c]));
      }
    }
    std::printf("wall loads: max |dF| %.3g of the largest\n", fscale > 0 ? dload / fscale : 0.0);
    f.check(dload <= 1e-6 * fscale + 1e-300, "wall loads beyond round-off");
  }
  // A checkpoint of the N-rank state (the whole form): the same bytes on every rank; read on one
  // rank (no link) and on N ranks (a new link), the state at the checkpoint bit for bit (every
  // particle by id, every contact history by its pair of ids); 200 steps on, both within
  // round-off of the run that wrote it (their lists are built afresh: other sums' order).
  {
    std::stringstream ck;
    sim.write_checkpoint(ck);
    const std::string bytes = ck.str();
    const auto hashes = comm.all_values(static_cast<long>(std::hash<std::string>{}(bytes) >> 1));
    f.check(std::all_of(hashes.begin(), hashes.end(), [&](long h) { return h == hashes[0]; }),
            "the ranks' checkpoints differ");
    const auto pairs = pair_map(comm.all_rows(every_pair(sim, sim.row_keys()), 8));
    Sim solo(config);
    std::istringstream in1(bytes);
    solo.read_checkpoint(in1);
    auto again_run = std::make_shared<Run>(comm, d);
    Sim again(config, Exec(), again_run);
    std::istringstream in2(bytes);
    again.read_checkpoint(in2);
    bool same1 = false, same2 = false;
    position_gap(solo.snapshot(), got, same1);
    position_gap(again.snapshot(), got, same2);
    f.check(same1, "the checkpoint read on one rank is not the state that wrote it");
    f.check(same2, "the checkpoint read on " + std::to_string(comm.size()) +
                       " ranks is not the state that wrote it");
    const auto pairs1 = pair_map(every_pair(solo, solo.particles().id));
    const auto pairs2 = pair_map(comm.all_rows(every_pair(again, again.row_keys()), 8));
    f.check(pairs1 == pairs, "contact histories read on one rank differ");
    f.check(pairs2 == pairs,
            "contact histories read on " + std::to_string(comm.size()) + " ranks differ");
    for (int k = 0; k < 200; ++k) {
      sim.step();
      solo.step();
      again.step();
    }
    const auto after = sim.snapshot();
    bool unused = false;
    const double gap1 = position_gap(solo.snapshot(), after, unused);
    const double gap2 = position_gap(again.snapshot(), after, unused);
    double r_min = 1e300;
    for (const auto& q : after)
      r_min = std::min(r_min, q.radius);
    if (rank == 0)
      std::printf("checkpoint: %zu bytes, %zu contact histories; read on 1 and on %d ranks: the "
                  "state bit for bit; 200 steps on: |dx| %.3g and %.3g r_min\n",
                  bytes.size(), pairs.size(), comm.size(), gap1 / r_min, gap2 / r_min);
    f.check(gap1 <= 1e-9 * r_min && gap2 <= 1e-9 * r_min, "resumed runs beyond round-off");
  }
  // Histories across a migration: a list build between two steps (the same skin and table) with
  // the cut planes rebalanced first, so that many particles change rank with their records;
  // every contact history, by its pair of ids, bit for bit before and after.
  {
    const auto before = pair_map(comm.all_rows(every_pair(sim, sim.row_keys()), 8));
    const long moved0 = run->sum_over_ranks(run->migrations());
    run->set_rebalance(1e-9); // any imbalance at all: the cuts move
    sim.rebuild_now();
    const auto after = pair_map(comm.all_rows(every_pair(sim, sim.row_keys()), 8));
    const long moved = run->sum_over_ranks(run->migrations()) - moved0;
    if (rank == 0)
      std::printf("a build between steps: %ld particles migrated, %zu contact histories before, "
                  "%zu after, %s\n",
                  moved, before.size(), after.size(), after == before ? "bit for bit" : "DIFFER");
    f.check(after == before, "contact histories changed across a migration");
  }
  const long failed = comm.sum(static_cast<long>(f.count));
  if (rank == 0)
    std::printf("%s\n", failed == 0 ? "ok" : "FAILED");
  return failed == 0 ? 0 : 1;
}
