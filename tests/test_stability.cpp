// Numerical stability stress tests, with the run-time watchdog (kernels/watchdog.hpp) checking
// every kWatchdogEvery steps as the app does:
//  - time-step sweep: the rolling sphere, a polydisperse pack deposited under gravity and
//    head-on collisions at dt = 0.05 ... 5 Rayleigh times: accurate below the measured onset of
//    instability, stopped by the watchdog (never NaN in the saved state) above it;
//  - energy: an elastic frictionless gas in a closed box conserves energy over 1e5 steps, a
//    damped one never gains energy;
//  - rest: a sphere on a plane and a settled pack stay at rest (CDT, EPSD); on a slope steeper
//    than psi a sphere rolls, on a gentler one it stays;
//  - hard cases: size ratio 10:1, a sphere in a corner of two walls, twelve spheres hitting one
//    at once, a wall driven into a dense pack, a head-on collision at 20 m/s.
// Every kind of scenario is compared between the backends (a sweep at chosen points, a long run
// over its first part): the non-Serial ones must give the Serial result bit for bit
// (per-particle state and the watchdog's verdict; sums by parallel reductions to 1e-12).
// Measured numbers are printed as "[ measured ]" and summarised in docs/results.md.
#include "backends.hpp"
#include "kernels/host_grid.hpp"
#include "kernels/simulation.hpp"
#include "kernels/spatial_sort.hpp"
#include "kernels/watchdog.hpp"
#include "setup/simulation_config.hpp"
#include "validate/rolling_sphere.hpp"
#include "validate/scene_builders.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using namespace rolldem;
using scene::RollingModel;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

template <class T>
struct Tag {
  using type = T;
};

template <class View>
auto host(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

// A host copy of an n x 3 particle array in id (input) order: the simulation renumbers its
// particles when it sorts them spatially (kernels/spatial_sort.hpp).
template <class Space, class View>
Kokkos::View<double* [3], Kokkos::HostSpace> by_id(const Simulation<Space>& sim, const View& v) {
  const auto h = host(v);
  const std::vector<int> index = sim.index_of_ids();
  Kokkos::View<double* [3], Kokkos::HostSpace> out("by_id", index.size());
  for (size_t k = 0; k < index.size(); ++k)
    for (int d = 0; d < 3; ++d)
      out(k, d) = index[k] >= 0 ? h(index[k], d) : std::nan("");
  return out;
}

// One scenario's result: what must agree between backends, and the physics numbers it measured.
struct Outcome {
  std::vector<double> state; // x, v, w of every particle (must be bitwise equal)
  std::vector<double> sums;  // from parallel reductions (1e-12 relative)
  std::string verdict;       // the watchdog's: "" or "<guard> at step <n>, particle <i>"
  std::map<std::string, double> m;
  double at(const std::string& k) const { return m.at(k); }
};

std::map<std::string, Outcome>& serial_outcomes() {
  static std::map<std::string, Outcome> cache;
  return cache;
}

void expect_same(const Outcome& ref, const Outcome& o, const std::string& key) {
  ASSERT_EQ(ref.state.size(), o.state.size()) << key;
  double dmax = 0;
  for (size_t k = 0; k < ref.state.size(); ++k)
    if (!(ref.state[k] == o.state[k] || (std::isnan(ref.state[k]) && std::isnan(o.state[k]))))
      dmax = std::max(dmax, std::isfinite(ref.state[k] - o.state[k])
                                ? std::fabs(ref.state[k] - o.state[k])
                                : HUGE_VAL);
  printf("[ measured ] %s: backend vs Serial: max |difference| of %zu state values = %.3g, "
         "verdicts \"%s\" / \"%s\"\n",
         key.c_str(), ref.state.size(), dmax, ref.verdict.c_str(), o.verdict.c_str());
  EXPECT_EQ(dmax, 0.0) << key << ": the backends must agree bit for bit";
  EXPECT_EQ(ref.verdict, o.verdict) << key;
  ASSERT_EQ(ref.sums.size(), o.sums.size()) << key;
  for (size_t k = 0; k < ref.sums.size(); ++k) {
    // A blown-up run: the same inf or NaN on both.
    if (ref.sums[k] != o.sums[k] && !(std::isnan(ref.sums[k]) && std::isnan(o.sums[k]))) {
      EXPECT_NEAR(ref.sums[k], o.sums[k], 1e-12 * std::fabs(ref.sums[k]) + 1e-300)
          << key << " sum " << k;
    }
  }
}

// Runs `fn` on Space; for a backend other than Serial also on Serial (cached, so the Serial
// typed test reuses it) and compares the two. With compare = false a backend other than Serial
// only re-checks the Serial outcome: the long sweeps run on Serial, and each kind of scenario
// is compared on the other backends at chosen points (an OpenMP step of a few particles costs
// ~10 thread synchronisations, which a loaded CI machine makes slow).
template <class Space, class Fn>
Outcome outcome(const std::string& key, Fn fn, bool compare = true) {
  auto serial = [&]() -> const Outcome& {
    auto& cache = serial_outcomes();
    auto it = cache.find(key);
    if (it == cache.end())
      it = cache.emplace(key, fn(Tag<Kokkos::Serial>{})).first;
    return it->second;
  };
  if constexpr (std::is_same_v<Space, Kokkos::Serial>) {
    return serial();
  } else {
    if (!compare)
      return serial();
    Outcome o = fn(Tag<Space>{});
    expect_same(serial(), o, key);
    return o;
  }
}

// A Simulation under the watchdog, checked as the app checks it.
template <class Space>
struct Watched {
  Simulation<Space> sim;
  Watchdog<Space> dog;
  std::optional<WatchdogFailure> failure;
  double max_overlap = 0;
  std::function<void()> on_check; // after every passed check (e.g. to record energies)
  long layout_ = -1;
  std::vector<int> index_;

  explicit Watched(const scene::Scene& s) : sim(simulation_config(s)), dog(sim) { check(); }

  // Current index of particle `id`, cached until the simulation renumbers its particles: for
  // the per-step samples, which must cost far less than a step.
  int at(int id) {
    if (layout_ != sim.layout_version()) {
      index_ = sim.index_of_ids();
      layout_ = sim.layout_version();
    }
    return index_.at(id);
  }

  bool check() {
    if (failure)
      return false;
    failure = dog.check(sim);
    if (failure)
      return false;
    max_overlap = std::max(max_overlap, dog.last_scan().overlap);
    if (on_check)
      on_check();
    return true;
  }
  // Up to n steps, checking every kWatchdogEvery steps (and after the last); `each` runs after
  // every step and returns false to stop. Returns false if the watchdog stopped the run.
  template <class Each>
  bool advance(long n, Each each, bool record = false) {
    for (long k = 1; k <= n; ++k) {
      sim.step(record);
      const bool more = each();
      if ((sim.steps() % kWatchdogEvery == 0 || k == n || !more) && !check())
        return false;
      if (!more)
        break;
    }
    return true;
  }
  bool advance(long n) {
    return advance(n, [] { return true; });
  }

  std::string verdict() const {
    if (!failure)
      return "";
    return failure->guard + " at step " + std::to_string(failure->step) + ", particle " +
           std::to_string(failure->particle.id);
  }
  // Kinetic + elastic (Hertz normal) + gravitational energy at the last check.
  double energy() const {
    const auto& s = dog.last_scan();
    return s.kinetic + s.elastic + s.potential;
  }
};

template <class Space>
void add_state(Outcome& o, const Simulation<Space>& sim) {
  auto x = by_id(sim, sim.particles().x);
  auto v = by_id(sim, sim.particles().v);
  auto w = by_id(sim, sim.particles().omega);
  for (int i = 0; i < sim.n(); ++i)
    for (int d = 0; d < 3; ++d)
      o.state.insert(o.state.end(), {x(i, d), v(i, d), w(i, d)});
}

template <class Space>
Outcome finish(const Watched<Space>& run) {
  Outcome o;
  add_state(o, run.sim);
  o.verdict = run.verdict();
  o.sums = {run.dog.last_scan().kinetic, run.dog.last_scan().elastic};
  o.m["max_overlap"] = run.max_overlap;
  o.m["stopped"] = run.failure ? 1 : 0;
  return o;
}

// The last good state the watchdog keeps (what the app saves as failure_state.csv) is finite.
template <class Space>
bool saved_state_is_finite(const Watched<Space>& run) {
  const WatchdogGoodState pack = run.dog.failure_state();
  for (const auto& p : pack.particles)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(p.position[d]) || !std::isfinite(p.velocity[d]) ||
          !std::isfinite(p.angular_velocity[d]))
        return false;
  return !pack.particles.empty();
}

// --- scenes ---------------------------------------------------------------------------------

// Two glass spheres of radius 1 mm meeting head on at relative speed v0 (no gravity).
scene::Scene head_on(double e, double v0, double dt_fraction, double r2 = 1e-3) {
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", e, 0, 0)});
  const double r1 = 1e-3, gap = 1e-5;
  s.particles = {validation::ball(r1, {-r1 - gap / 2, 0, 0}, {v0 / 2, 0, 0}, "glass"),
                 validation::ball(r2, {r2 + gap / 2, 0, 0}, {-v0 / 2, 0, 0}, "glass")};
  s.simulation.dt_rayleigh_fraction = dt_fraction;
  s.simulation.duration = 1;
  return s;
}

// --- the typed suite -------------------------------------------------------------------------

// Stability: fast enough for the sanitizer build; StabilityLong (ctest label "slow"): the sweeps
// and the 1e5-step runs.
template <class T>
class Stability : public ::testing::Test {};
TYPED_TEST_SUITE(Stability, rolldem::test::Backends, BackendNames);
template <class T>
class StabilityLong : public ::testing::Test {};
TYPED_TEST_SUITE(StabilityLong, rolldem::test::Backends, BackendNames);

const char* model_name(RollingModel m) {
  return m == RollingModel::Cdt ? "cdt" : m == RollingModel::Epsd ? "epsd" : "frictionless";
}

// Fig. 1 sphere, psi = 15 deg: stopping distance against the exact solution.
template <class Space>
Outcome rolling_sweep_point(RollingModel model, double f) {
  scene::Scene s = validation::fig1::fig1_scene({15}, model);
  s.simulation.dt_rayleigh_fraction = f;
  s.simulation.duration = 1;
  Watched<Space> run(s);
  const auto ex = validation::fig1::exact(15);
  bool rolled = false;
  double t_stop = -1, v_max = 0, x_stop = 0, v_end = 0;
  // Runs to 0.6 s (the exact stop is at 0.38 s): the first time v <= 0 after rolling is the
  // stop (distance and time are taken there); |v| at 0.6 s tells a sphere at rest from one that
  // still rocks on its tangential spring (past its stability limit it swings through v = 0):
  // "at rest" is |v| below 0.1 % of v0 there.
  run.advance(static_cast<long>(0.6 / run.sim.dt()), [&] {
    auto v = host(run.sim.particles().v); // no copy on host backends
    auto w = host(run.sim.particles().omega);
    const int i = run.at(0);
    v_max = std::max(v_max, std::fabs(v(i, 0)));
    v_end = std::fabs(v(i, 0));
    if (std::fabs(v(i, 0) - w(i, 1) * validation::fig1::kR) < 1e-4)
      rolled = true;
    if (rolled && t_stop < 0 && v(i, 0) <= 1e-6) {
      t_stop = run.sim.time();
      x_stop = by_id(run.sim, run.sim.particles().x)(0, 0);
    }
    return true;
  });
  Outcome o = finish(run);
  o.m["distance_error"] =
      (t_stop > 0 ? x_stop : by_id(run.sim, run.sim.particles().x)(0, 0)) / ex.s - 1;
  o.m["t_stop"] = t_stop;
  o.m["at_rest"] = t_stop > 0 && v_end < 1e-3 * validation::fig1::kV0 ? 1 : 0; // < 0.1 % of v0
  o.m["v_end"] = v_end;
  o.m["v_max"] = v_max;
  printf("[ measured ] rolling sphere %s dt = %.2f t_R: distance rel err %+.2e, stops at %.4f s "
         "(exact %.4f), |vx| %.1e m/s at 0.6 s, max |vx| %.3f m/s, watchdog \"%s\"\n",
         model_name(model), f, o.at("distance_error"), t_stop, ex.t_stop, v_end, v_max,
         o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(StabilityLong, SweepRollingSphereIsAccurateUpToThreeRayleighTimes) {
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    for (double f : {0.05, 0.2, 0.5, 1.0, 2.0, 3.0}) {
      const Outcome o = outcome<TypeParam>(
          std::string("rolling ") + model_name(model) + " " + std::to_string(f),
          [&](auto t) { return rolling_sweep_point<typename decltype(t)::type>(model, f); },
          f == 3.0);
      // The DEM sphere's stopping distance converges to the rigid-body one: EPSD's rolling spring
      // stores ~2e-4 of it (4e-4 measured at 3 t_R); CDT's stick spring, k_r = I / (5 dt_s)^2,
      // takes ~4 steps to reach the cap while the sphere spins up: measured 6.6e-5 at 0.05 t_R and
      // 7.2e-5 at 0.2 (dt_s = 0.2 t_R for both), then first order in dt (3.6e-4 at 1, 1.09e-3 at
      // 3).
      EXPECT_LT(std::fabs(o.at("distance_error")), f <= 2.0 ? 1e-3 : 1.5e-3)
          << model_name(model) << " f " << f;
      EXPECT_GT(o.at("t_stop"), 0) << model_name(model) << " f " << f;
      EXPECT_EQ(o.at("at_rest"), 1) << model_name(model) << " f " << f;
      EXPECT_EQ(o.verdict, "") << model_name(model) << " f " << f;
    }
    // At 5 t_R (EPSD) or 7 t_R (CDT, whose stiff stick spring holds the spin and so the
    // rocking on the tangential spring down) the tangential spring (period ~ 4.8 t_R x 2 pi / 2
    // here) is past its stability limit: the Coulomb cap keeps it bounded, but the sphere never
    // comes to rest (it still rocks at 2-3 mm/s at 0.6 s, 0.22 s after the exact stop).
    const double past = model == RollingModel::Cdt ? 7.0 : 5.0;
    const Outcome o = outcome<TypeParam>(
        std::string("rolling ") + model_name(model) + " past",
        [&](auto t) { return rolling_sweep_point<typename decltype(t)::type>(model, past); },
        false);
    EXPECT_EQ(o.at("at_rest"), 0) << model_name(model);
    EXPECT_LE(o.at("v_max"), validation::fig1::kV0 * (1 + 1e-9)) << model_name(model);
  }
}

// Beyond: the tangential spring's limit (~4.8 t_R; CDT's stick spring damps the rocking it
// drives below 0.1 % of v0 until ~5.5 t_R) and the normal one (~8 t_R, where the sphere starts to
// bounce and the watchdog stops it).
TYPED_TEST(StabilityLong, SweepRollingSphereOnsetOfInstability) {
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    double creeps = -1, stopped = -1;
    for (double f = 3.5; f <= 12.01 && stopped < 0; f += 0.5) {
      const std::string key = std::string("rolling ") + model_name(model) + " " + std::to_string(f);
      auto point = [&](auto t) {
        return rolling_sweep_point<typename decltype(t)::type>(model, f);
      };
      const Outcome o = outcome<TypeParam>(key, point, false);
      if (creeps < 0 && o.at("at_rest") == 0)
        creeps = f;
      if (!o.verdict.empty()) {
        stopped = f;
        outcome<TypeParam>(key, point); // the stopped run, on every backend
      }
    }
    printf("[ measured ] rolling sphere %s: never comes to rest from dt = %.1f t_R, stopped by the "
           "watchdog from %.1f t_R\n",
           model_name(model), creeps, stopped);
    EXPECT_GT(creeps, 3.0) << model_name(model);
    EXPECT_LE(creeps, model == RollingModel::Cdt ? 7.0 : 5.0) << model_name(model);
    EXPECT_GT(stopped, 0) << model_name(model) << ": not stopped up to 12 t_R";
  }
}

namespace {

template <class Space>
Outcome pack_sweep_point(RollingModel model, double f) {
  Watched<Space> run(validation::pack_scene(model, f));
  run.advance(static_cast<long>(0.05 / run.sim.dt()));
  Outcome o = finish(run);
  double zc = 0;
  auto x = by_id(run.sim, run.sim.particles().x);
  for (int i = 0; i < run.sim.n(); ++i)
    zc += x(i, 2) / run.sim.n();
  o.m["zc"] = zc;
  o.m["ke"] = run.dog.last_scan().kinetic;
  o.m["saved_finite"] = run.failure ? saved_state_is_finite(run) : 1;
  o.m["mentions_dt"] =
      run.failure && run.failure->message.find("Rayleigh time") != std::string::npos;
  printf("[ measured ] pack %s dt = %.2f t_R: centre height %.4f mm, kinetic energy %.3e J, "
         "deepest overlap %.3f r, watchdog \"%s\"\n",
         model_name(model), f, 1e3 * zc, o.at("ke"), o.at("max_overlap"), o.verdict.c_str());
  if (run.failure)
    printf("             %s\n", run.failure->message.c_str());
  return o;
}

} // namespace

// Measured onset (dt / t_R, 0.1 resolution): frictionless 1.8, CDT 1.5, EPSD 1.4 (see
// docs/results.md). Below 1: the deposit is the same as at 0.05 t_R in the bulk (centre of
// mass height within 4%, the spread of random packings of 200 spheres); at 2 t_R: stopped.
TYPED_TEST(StabilityLong, SweepPackIsStableBelowTheOnsetAndStoppedAboveIt) {
  for (RollingModel model : {RollingModel::None, RollingModel::Cdt, RollingModel::Epsd}) {
    auto point = [&](double f) {
      return outcome<TypeParam>(
          std::string("pack ") + model_name(model) + " " + std::to_string(f),
          [&](auto t) { return pack_sweep_point<typename decltype(t)::type>(model, f); }, f >= 1.0);
    };
    const Outcome ref = point(0.05);
    ASSERT_EQ(ref.verdict, "");
    for (double f : {0.2, 0.5, 1.0}) {
      const Outcome o = point(f);
      EXPECT_EQ(o.verdict, "") << model_name(model) << " f " << f;
      EXPECT_NEAR(o.at("zc"), ref.at("zc"), 0.04 * ref.at("zc")) << model_name(model) << " f " << f;
      EXPECT_LT(o.at("max_overlap"), 0.05) << model_name(model) << " f " << f;
      EXPECT_LT(o.at("ke"), 3 * ref.at("ke") + 1e-6) << model_name(model) << " f " << f;
    }
    const Outcome bad = point(2.0);
    EXPECT_NE(bad.verdict, "") << model_name(model) << ": not stopped at 2 t_R";
    EXPECT_EQ(bad.at("saved_finite"), 1) << model_name(model);
    EXPECT_EQ(bad.at("mentions_dt"), 1) << model_name(model) << ": the message must blame dt";
  }
}

// The same deposit at 2 t_R (a few hundred steps): the watchdog stops it before anything is
// written, blames dt, and the state it keeps is finite.
// Between two checks a blowing-up run has huge, infinite or NaN positions: the host grids of
// the spatial sort must stay small (a key table of at most 8n + 64 cells) and still give a valid
// order, or a list rebuild would try to allocate gigabytes (measured before the cap: 9 minutes and
// ~4 GB for one rebuild).
TEST(StabilityGrids, BlownUpCoordinatesKeepTheHostGridsSmall) {
  const int n = 6;
  Kokkos::View<double* [3], Kokkos::HostSpace> x("x", n);
  const double inf = HUGE_VAL,
               values[n][3] = {{0, 0, 0},      {1e-3, 2e-3, 0},      {1e300, -1e300, 5},
                               {inf, 0, -inf}, {std::nan(""), 1, 2}, {-3e200, 1e250, 0}};
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      x(i, d) = values[i][d];
  const std::vector<int> perm = spatial_order(x, n, 2.5e-3);
  std::vector<int> sorted = perm;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(sorted[i], i) << "a permutation";
  // The grids of a normal cloud are those of floor(extent / cell), uncapped.
  EXPECT_EQ(grid_cells(0.1, 2.5e-3, 1000), 40);
  EXPECT_EQ(grid_cells(0.1, 2.5e-3, 10), 10);
  EXPECT_EQ(grid_cells(std::nan(""), 2.5e-3, 10), 1);
  EXPECT_EQ(grid_cells(inf, 2.5e-3, 10), 10);
}

TYPED_TEST(Stability, BlowingUpPackIsStoppedAndTheCauseNamed) {
  for (RollingModel model : {RollingModel::None, RollingModel::Cdt, RollingModel::Epsd}) {
    const Outcome bad = outcome<TypeParam>(
        std::string("pack ") + model_name(model) + " " + std::to_string(2.0),
        [&](auto t) { return pack_sweep_point<typename decltype(t)::type>(model, 2.0); });
    EXPECT_NE(bad.verdict, "") << model_name(model);
    EXPECT_EQ(bad.at("saved_finite"), 1) << model_name(model);
    EXPECT_EQ(bad.at("mentions_dt"), 1) << model_name(model);
  }
}

// The onset itself, at 0.1 t_R resolution: the first dt at which the watchdog stops the
// deposit. The documented stable range (docs/results.md) is dt <= 1 t_R for all three.
TYPED_TEST(StabilityLong, SweepPackOnsetOfInstability) {
  for (RollingModel model : {RollingModel::None, RollingModel::Cdt, RollingModel::Epsd}) {
    double onset = -1;
    for (int k = 10; k <= 20 && onset < 0; ++k) {
      const double f = 0.1 * k;
      const Outcome o = outcome<TypeParam>(
          std::string("pack ") + model_name(model) + " " + std::to_string(f),
          [&](auto t) { return pack_sweep_point<typename decltype(t)::type>(model, f); }, false);
      if (!o.verdict.empty())
        onset = f;
    }
    printf("[ measured ] pack %s: unstable from dt = %.1f t_R\n", model_name(model), onset);
    EXPECT_GT(onset, 1.05) << model_name(model);
    EXPECT_LE(onset, 2.0) << model_name(model);
  }
}

namespace {

template <class Space>
Outcome collision_point(double e, double v0, double f, double r2 = 1e-3) {
  Watched<Space> run(head_on(e, v0, f, r2));
  const double r1 = 1e-3;
  int apart = 0;
  double deepest = 0; // the watchdog samples every 100 steps; the contact lasts ~10-100
  // Until clearly apart, then 100 more steps, so the watchdog has a check after the contact.
  run.advance(200000, [&] {
    auto x = host(run.sim.particles().x);
    const double gap = x(run.at(1), 0) - x(run.at(0), 0) - (r1 + r2);
    deepest = std::max(deepest, -gap / std::min(r1, r2));
    if (gap > 1e-4)
      ++apart;
    return apart < 100;
  });
  auto v = by_id(run.sim, run.sim.particles().v);
  Outcome o = finish(run);
  o.m["max_overlap"] = deepest;
  const double m1 = r1 * r1 * r1, m2 = r2 * r2 * r2; // masses / (rho 4/3 pi)
  const double p0 = (m1 - m2) * v0 / 2, p1 = m1 * v(0, 0) + m2 * v(1, 0);
  o.m["e"] = (v(1, 0) - v(0, 0)) / v0;
  o.m["momentum_error"] = std::fabs(p1 - p0) / ((m1 + m2) * v0 / 2);
  printf(
      "[ measured ] head-on e = %.2f, v = %g m/s, r2/r1 = %g, dt = %.2f t_R: e_sim %.5f (rel err "
      "%+.2e), |dp|/p %.1e, deepest overlap %.3f r, watchdog \"%s\"\n",
      e, v0, r2 / r1, f, o.at("e"), o.at("e") / e - 1, o.at("momentum_error"), o.at("max_overlap"),
      o.verdict.c_str());
  return o;
}

} // namespace

// Measured: at 0.2 t_R the restitution is within 1.1% up to 10 m/s (2.4% at 30 m/s, e = 0.5);
// at 0.5 t_R errors reach 5-15% at 10-30 m/s; at 2 t_R the pair leaves several times faster
// than it came (e_sim 2-15): the watchdog's energy rule stops the run.
TYPED_TEST(Stability, SweepHeadOnCollisionsAreAccurateAtTheDefaultStepAndStoppedWhenUnstable) {
  for (double v0 : {1.0, 10.0}) {
    auto point = [&](double f) {
      return outcome<TypeParam>(
          "head-on " + std::to_string(v0) + " " + std::to_string(f),
          [&](auto t) { return collision_point<typename decltype(t)::type>(0.75, v0, f); });
    };
    const Outcome good = point(0.2);
    EXPECT_NEAR(good.at("e"), 0.75, 0.011 * 0.75) << "v0 " << v0;
    EXPECT_EQ(good.verdict, "") << "v0 " << v0;
    const Outcome bad = point(2.0);
    EXPECT_GT(bad.at("e"), 1.5) << "v0 " << v0 << ": expected the unstable rebound";
    EXPECT_EQ(bad.verdict.rfind("energy", 0), 0u) << "v0 " << v0 << ": " << bad.verdict;
  }
}

// --- energy ---------------------------------------------------------------------------------

namespace {

// Kinetic + Hertz elastic energy at every check (every kWatchdogEvery steps): the largest
// deviation from the start and the largest rise between two checks, relative to the start.
template <class Space>
Outcome gas_run(double e, double friction_deg, double psi, RollingModel model, long steps) {
  Watched<Space> run(validation::gas_box(e, friction_deg, psi, model));
  const double e0 = run.energy();
  double max_dev = 0, max_rise = 0, prev = e0, contacts = 0;
  run.on_check = [&] {
    const double en = run.energy();
    max_dev = std::max(max_dev, std::fabs(en - e0) / e0);
    max_rise = std::max(max_rise, (en - prev) / e0);
    contacts += run.dog.last_scan().overlap > 0;
    prev = en;
  };
  run.advance(steps);
  Outcome o = finish(run);
  o.m["max_dev"] = max_dev;
  o.m["max_rise"] = max_rise;
  o.m["final"] = (prev - e0) / e0;
  printf("[ measured ] gas e = %.2f, friction %g deg, %s, %ld steps: energy max |E - E0|/E0 = "
         "%.2e, final %+.2e, largest rise between checks %.2e E0 (contacts at %.0f of %ld "
         "checks), watchdog \"%s\"\n",
         e, friction_deg, model_name(model), run.sim.steps(), max_dev, o.at("final"), max_rise,
         contacts, run.dog.checks(), o.verdict.c_str());
  return o;
}

} // namespace

// Bound: |E - E0| < 2e-3 E0 at every check over 1e5 steps (measured 7.4e-4: the energy stored
// in the Hertz contacts at a check is exact, the integration error of the contacts in progress
// is what shows). On other backends: the first 2e4 steps, bit for bit.
TYPED_TEST(StabilityLong, ElasticGasInAClosedBoxConservesEnergy) {
  const Outcome o = outcome<TypeParam>(
      "gas elastic",
      [&](auto t) {
        return gas_run<typename decltype(t)::type>(1.0, 0, 0, RollingModel::None, 100000);
      },
      false);
  EXPECT_EQ(o.verdict, "");
  EXPECT_LT(o.at("max_dev"), 2e-3);
  const Outcome early = outcome<TypeParam>("gas elastic 20000", [&](auto t) {
    return gas_run<typename decltype(t)::type>(1.0, 0, 0, RollingModel::None, 20000);
  });
  EXPECT_LT(early.at("max_dev"), 2e-3);
}

TYPED_TEST(StabilityLong, DampedGasNeverGainsEnergy) {
  for (RollingModel model : {RollingModel::None, RollingModel::Cdt}) {
    const bool rough = model != RollingModel::None;
    const Outcome o = outcome<TypeParam>(
        std::string("gas damped ") + model_name(model),
        [&](auto t) {
          return gas_run<typename decltype(t)::type>(0.75, rough ? 30 : 0, rough ? 20 : 0, model,
                                                     30000);
        },
        false);
    const Outcome early =
        outcome<TypeParam>(std::string("gas damped 5000 ") + model_name(model), [&](auto t) {
          return gas_run<typename decltype(t)::type>(0.75, rough ? 30 : 0, rough ? 20 : 0, model,
                                                     5000);
        });
    EXPECT_LE(early.at("max_rise"), 0.0) << model_name(model);
    EXPECT_EQ(o.verdict, "");
    EXPECT_LE(o.at("max_rise"), 0.0) << model_name(model);
    EXPECT_LT(o.at("final"), -0.3) << model_name(model) << ": the damping must dissipate";
  }
}

// --- rest -----------------------------------------------------------------------------------

namespace {

struct RestStats {
  double v = 0, w = 0, drift = 0; // largest |v|, |w|, |x - x_start| over particles and steps
};

// `steps` steps, sampled every 10: the largest speed, spin and displacement since the start.
template <class Space>
RestStats watch_rest(Watched<Space>& run, long steps) {
  auto x0 = by_id(run.sim, run.sim.particles().x);
  auto start = Kokkos::View<double* [3], Kokkos::HostSpace>("x0", run.sim.n());
  Kokkos::deep_copy(start, x0);
  RestStats r;
  run.advance(steps, [&] {
    if (run.sim.steps() % 10)
      return true;
    auto x = host(run.sim.particles().x);
    auto v = host(run.sim.particles().v);
    auto w = host(run.sim.particles().omega);
    for (int k = 0; k < run.sim.n(); ++k) {
      const int i = run.at(k);
      r.v = std::max(r.v, std::hypot(v(i, 0), v(i, 1), v(i, 2)));
      r.w = std::max(r.w, std::hypot(w(i, 0), w(i, 1), w(i, 2)));
      r.drift = std::max(
          r.drift, std::hypot(x(i, 0) - start(k, 0), x(i, 1) - start(k, 1), x(i, 2) - start(k, 2)));
    }
    return true;
  });
  return r;
}

// `steps` steps (sampled), then `late` more: the velocity, spin and displacement over the late
// part tell creep (constant rate) from a transient, and its mean acceleration a rolling one.
template <class Space>
Outcome sphere_rest(RollingModel model, double psi, double slope_deg, long steps, long late = 0) {
  Watched<Space> run(validation::fig1::sphere_on_plane(model, psi, slope_deg));
  const RestStats r = watch_rest(run, steps);
  auto v1 = by_id(run.sim, run.sim.particles().v);
  const double x1 = by_id(run.sim, run.sim.particles().x)(0, 0), vx1 = v1(0, 0),
               t1 = run.sim.time();
  run.advance(late);
  auto v2 = by_id(run.sim, run.sim.particles().v);
  auto w2 = by_id(run.sim, run.sim.particles().omega);
  const double x2 = by_id(run.sim, run.sim.particles().x)(0, 0), t2 = run.sim.time();
  Outcome o = finish(run);
  o.m["v"] = r.v;
  o.m["w"] = r.w;
  o.m["drift"] = r.drift;
  o.m["dt"] = run.sim.dt();
  o.m["late_drift"] = std::fabs(x2 - x1);
  o.m["late_v"] = std::hypot(v2(0, 0), v2(0, 1), v2(0, 2));
  o.m["late_w"] = std::hypot(w2(0, 0), w2(0, 1), w2(0, 2));
  o.m["late_a"] = late > 0 ? (v2(0, 0) - vx1) / (t2 - t1) : 0;
  printf("[ measured ] sphere on a %g deg slope, psi %g deg, %s: over %ld steps max |v| %.2e m/s, "
         "|w| %.2e rad/s, drift %.2e m; over the next %ld: moved %.3e m, |v| %.3e m/s, |w| r %.3e "
         "m/s, acceleration %.5f m/s^2; watchdog \"%s\"\n",
         slope_deg, psi, model_name(model), steps, r.v, r.w, r.drift, late, o.at("late_drift"),
         o.at("late_v"), o.at("late_w") * validation::fig1::kR, o.at("late_a"), o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(StabilityLong, SphereOnAPlaneStaysAtRest) {
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    const Outcome o = outcome<TypeParam>(
        std::string("rest sphere ") + model_name(model),
        [&](auto t) { return sphere_rest<typename decltype(t)::type>(model, 15, 0, 100000); },
        false);
    outcome<TypeParam>(std::string("rest sphere 5000 ") + model_name(model), [&](auto t) {
      return sphere_rest<typename decltype(t)::type>(model, 15, 0, 5000);
    }); // compared on every backend
    EXPECT_EQ(o.verdict, "");
    // Started at the Hertz equilibrium: rounding only.
    EXPECT_LT(o.at("v"), 1e-9) << model_name(model);
    EXPECT_LT(o.at("w"), 1e-7) << model_name(model);
    EXPECT_LT(o.at("drift"), 1e-12) << model_name(model);
  }
}

// CDT's stick spring is sized for the default step (0.2 t_R, Simulation::stick_dt), not for dt:
// a sphere held on a 7 deg slope (psi = 10) settles to the same elastic deflection at dt = 0.2
// and 0.1 t_R (had the stiffness followed dt, k_r ~ 1/dt^2, the rolling part of the deflection
// would shrink 4x: ~8 % of the whole here); from 0.4 t_R on it follows dt (stability).
TYPED_TEST(Stability, CdtStickSpringIsTheSameAtFinerSteps) {
  auto settle = [](double f) {
    scene::Scene s = validation::fig1::sphere_on_plane(RollingModel::Cdt, 10, 7);
    s.simulation.dt_rayleigh_fraction = f;
    Simulation<TypeParam> sim(simulation_config(s));
    const double x0 = by_id(sim, sim.particles().x)(0, 0);
    while (sim.time() < 0.05)
      sim.step();
    EXPECT_LT(std::fabs(by_id(sim, sim.particles().v)(0, 0)), 1e-9) << "f " << f;
    return std::pair{by_id(sim, sim.particles().x)(0, 0) - x0, sim.stick_dt() / sim.rayleigh_dt()};
  };
  const auto [d2, s2] = settle(0.2);
  const auto [d1, s1] = settle(0.1);
  const auto [d4, s4] = settle(0.4);
  printf("[ measured ] CDT on a 7 deg slope: settled deflection %.4e m (dt 0.2 t_R), %.4e m (0.1), "
         "%.4e m (0.4)\n",
         d2, d1, d4);
  EXPECT_GT(d2, 0);
  EXPECT_LT(std::fabs(d1 / d2 - 1), 2e-3);
  EXPECT_NEAR(s2, 0.2, 1e-12);
  EXPECT_NEAR(s1, 0.2, 1e-12);
  EXPECT_NEAR(s4, 0.4, 1e-12);
  EXPECT_GT(d4 / d2 - 1, 1e-2); // the softer spring of the coarser step deflects more
}

// Rolling starts where gravity's moment about the contact, m g sin(theta) r, beats the rolling
// resistance tan(psi) r m g cos(theta): theta > psi. Then a = g (sin theta - tan psi cos theta)
// / 1.4 (no slip: friction 30 deg holds far beyond). Below psi, both models' rolling springs
// take the moment up elastically and hold: nothing creeps (the viscous CDT of before crept at
// w* = m g sin(theta) r dt / I, 3e-5 m/s on the 7 deg slope).
TYPED_TEST(StabilityLong, OnASlopeSteeperThanPsiItRollsGentlerItStays) {
  const double psi = 10, g = validation::fig1::kG;
  for (RollingModel model : {RollingModel::Cdt, RollingModel::Epsd}) {
    for (double slope : {0.5, 7.0}) {
      const Outcome stays = outcome<TypeParam>(
          "slope " + std::to_string(slope) + " " + model_name(model),
          [&](auto t) {
            return sphere_rest<typename decltype(t)::type>(model, psi, slope, 20000, 60000);
          },
          false);
      EXPECT_EQ(stays.verdict, "");
      EXPECT_LT(stays.at("late_drift"), 1e-12) << slope << " " << model_name(model);
      EXPECT_LT(stays.at("late_v"), 1e-12) << slope << " " << model_name(model);
      EXPECT_LT(stays.at("late_w") * validation::fig1::kR, 1e-12)
          << slope << " " << model_name(model);
    }
    const Outcome rolls = outcome<TypeParam>(
        std::string("slope 13 ") + model_name(model),
        [&](auto t) {
          return sphere_rest<typename decltype(t)::type>(model, psi, 13, 10000, 20000);
        },
        false);
    outcome<TypeParam>(std::string("slope 7 short ") + model_name(model), [&](auto t) {
      return sphere_rest<typename decltype(t)::type>(model, psi, 7, 3000, 3000);
    }); // compared on every backend
    const double th = 13 * kDeg;
    const double a = g * (std::sin(th) - std::tan(psi * kDeg) * std::cos(th)) / 1.4;
    EXPECT_EQ(rolls.verdict, "");
    EXPECT_NEAR(rolls.at("late_a"), a, 2e-3 * a) << model_name(model);
  }
}

namespace {

// The pack of pack_scene, deposited (0.15 s) and settled under background damping (50/s for
// `settle` s), then left alone for `steps` steps. Settling matters: 0.2 s at 50/s, or 0.4 s at
// a stronger 200/s, leave a sphere perched that falls within the next 1e5 steps (measured: up to
// 1.6 cm/s, 0.2 mm), 0.5 s at 50/s does not.
template <class Space>
Outcome pack_rest(RollingModel model, long steps, double deposit = 0.15, double settle = 0.5) {
  Watched<Space> run(validation::pack_scene(model, 0.2, 150));
  run.advance(static_cast<long>(deposit / run.sim.dt()));
  run.sim.set_damping_rate(50);
  run.advance(static_cast<long>(settle / run.sim.dt()));
  run.sim.set_damping_rate(0);
  run.dog.rebase(run.sim.rayleigh_dt());
  const double ke0 = run.dog.last_scan().kinetic;
  const RestStats r = watch_rest(run, steps);
  Outcome o = finish(run);
  o.m["v"] = r.v;
  o.m["w"] = r.w;
  o.m["drift"] = r.drift;
  o.m["ke"] = run.dog.last_scan().kinetic;
  printf("[ measured ] settled pack of %d, %s, then %ld steps undamped: kinetic energy %.2e -> "
         "%.2e J, max |v| %.2e m/s, |w| %.2e rad/s, drift %.2e m, watchdog \"%s\"\n",
         run.sim.n(), model_name(model), steps, ke0, o.at("ke"), r.v, r.w, r.drift,
         o.verdict.c_str());
  return o;
}

} // namespace

// EPSD holds a pack: what moves after the settling is a residual oscillation of ~1e-9 m and the
// free twist of spheres (no torsional resistance in the model).
TYPED_TEST(StabilityLong, SettledPackStaysAtRestWithEpsd) {
  const Outcome o = outcome<TypeParam>(
      "rest pack epsd",
      [&](auto t) { return pack_rest<typename decltype(t)::type>(RollingModel::Epsd, 100000); },
      false);
  outcome<TypeParam>("rest pack epsd short", [&](auto t) {
    return pack_rest<typename decltype(t)::type>(RollingModel::Epsd, 2000, 0.03, 0.02);
  }); // compared on every backend
  EXPECT_EQ(o.verdict, "");
  EXPECT_LT(o.at("v"), 1e-5);
  EXPECT_LT(o.at("w"), 1e-1);
  EXPECT_LT(o.at("drift"), 1e-7);
}

// CDT holds a pack as EPSD does (its stick spring; the viscous CDT of before let spheres perched
// in the surface creep off and fall: max |v| 7.5e-2 m/s over these 1e5 steps).
TYPED_TEST(StabilityLong, SettledPackStaysAtRestWithCdt) {
  const Outcome o = outcome<TypeParam>(
      "rest pack cdt",
      [&](auto t) { return pack_rest<typename decltype(t)::type>(RollingModel::Cdt, 100000); },
      false);
  outcome<TypeParam>("rest pack cdt short", [&](auto t) {
    return pack_rest<typename decltype(t)::type>(RollingModel::Cdt, 2000, 0.03, 0.02);
  }); // compared on every backend
  EXPECT_EQ(o.verdict, "");
  EXPECT_LT(o.at("v"), 1e-5);
  EXPECT_LT(o.at("w"), 1e-1);
  EXPECT_LT(o.at("drift"), 1e-7);
}

// --- hard cases -----------------------------------------------------------------------------

namespace {

// A sphere of radius 10 mm on a bed of 100 spheres of 1 mm (a 10 x 10 square lattice that just
// fills a 20 x 20 mm box), under gravity, settled with background damping: the floor carries
// the whole weight, nothing blows up (dt from the small spheres, 10x below the big one's).
template <class Space>
Outcome ten_to_one_rest(double duration = 0.1) {
  scene::Scene s =
      validation::empty_scene({validation::glass_material("glass", 0.75, 30, 0)}, {0, 0, -9.81});
  const double r = 1e-3, big = 10e-3, l = 20e-3;
  s.walls = validation::box_walls({0, 0, 0}, {l, l, 0.1}, "glass", false);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      s.particles.push_back(
          validation::ball(r, {r + 2 * r * i, r + 2 * r * j, r}, {0, 0, 0}, "glass"));
  // Rests on the four small spheres around the centre, (9 and 11 mm, 9 and 11 mm): their centres
  // are sqrt(2) mm off the axis, so the big one's centre is at r + sqrt((r + R)^2 - 2 r^2).
  const double z = r + std::sqrt((r + big) * (r + big) - 2 * r * r) + 1e-5;
  s.particles.push_back(validation::ball(big, {l / 2, l / 2, z}, {0, 0, 0}, "glass"));
  s.simulation.duration = 1;
  Watched<Space> run(s);
  run.sim.set_damping_rate(500);
  run.advance(
      static_cast<long>(duration / run.sim.dt()), [] { return true; }, true);
  Outcome o = finish(run);
  const auto loads = run.sim.wall_loads();
  double weight = 0;
  for (const auto& p : s.particles)
    weight += 2500 * 4.0 / 3.0 * kPi * p.radius * p.radius * p.radius * 9.81;
  o.m["floor"] = -loads[0].force.z / weight; // the floor pushes back: force on it is -z
  o.m["big_z"] = by_id(run.sim, run.sim.particles().x)(100, 2) - (z - 1e-5);
  o.m["big_v"] = std::fabs(by_id(run.sim, run.sim.particles().v)(100, 2));
  o.sums.push_back(loads[0].force.z);
  printf("[ measured ] 10:1 sphere on a bed of 100: floor load / weight = %.9f, big sphere sank "
         "%.3e m, |vz| %.2e m/s, deepest overlap %.4f r, dt %.3g s (%.2f of the big sphere's "
         "Rayleigh time), watchdog \"%s\"\n",
         o.at("floor"), -o.at("big_z"), o.at("big_v"), o.at("max_overlap"), run.sim.dt(),
         run.sim.dt() / (10 * run.sim.rayleigh_dt()), o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(StabilityLong, SizeRatioTenToOne) {
  const Outcome rest = outcome<TypeParam>(
      "10:1 rest", [](auto t) { return ten_to_one_rest<typename decltype(t)::type>(); }, false);
  outcome<TypeParam>("10:1 rest short",
                     [](auto t) { return ten_to_one_rest<typename decltype(t)::type>(0.005); });
  EXPECT_EQ(rest.verdict, "");
  EXPECT_NEAR(rest.at("floor"), 1.0, 1e-6);
  EXPECT_LT(rest.at("big_v"), 1e-6);
  EXPECT_LT(-rest.at("big_z"), 1e-5); // Hertz deflections of the bed: microns
  // Head on: small sphere at 5 m/s into the big one at rest frame (relative speed 5 m/s).
  const Outcome hit = outcome<TypeParam>("10:1 head-on", [](auto t) {
    return collision_point<typename decltype(t)::type>(0.75, 5.0, 0.2, 10e-3);
  });
  EXPECT_EQ(hit.verdict, "");
  EXPECT_NEAR(hit.at("e"), 0.75, 0.01 * 0.75);
  EXPECT_LT(hit.at("momentum_error"), 1e-12);
}

namespace {

// A sphere pushed into the corner of the floor and the left wall by gravity tilted 30 deg
// (frictionless, so the static problem is determinate), settled with background damping: the
// walls carry m g cos 30 and m g sin 30.
template <class Space>
Outcome corner() {
  const double th = 30 * kDeg, g = 9.81, r = 1e-3;
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", 0.75, 0, 0)},
                                           {-g * std::sin(th), 0, -g * std::cos(th)});
  s.walls = {validation::plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "glass"),
             validation::plane_wall("left", {0, 0, 0}, {1, 0, 0}, "glass")};
  s.particles = {validation::ball(r, {r + 1e-6, 0, r + 1e-6}, {0, 0, 0}, "glass")};
  s.simulation.duration = 1;
  Watched<Space> run(s);
  run.sim.set_damping_rate(2000);
  run.advance(20000);
  run.sim.set_damping_rate(0);
  run.dog.rebase(run.sim.rayleigh_dt());
  const RestStats rest = watch_rest(run, 10000);
  run.advance(
      1, [] { return true; }, true);
  const auto loads = run.sim.wall_loads();
  const double m = 2500 * 4.0 / 3.0 * kPi * r * r * r;
  Outcome o = finish(run);
  o.m["floor"] = -loads[0].force.z / (m * g * std::cos(th));
  o.m["left"] = -loads[1].force.x / (m * g * std::sin(th));
  o.m["v"] = rest.v;
  o.m["drift"] = rest.drift;
  o.sums.insert(o.sums.end(), {loads[0].force.z, loads[1].force.x});
  printf("[ measured ] corner: floor load / m g cos30 = %.9f, wall load / m g sin30 = %.9f, "
         "then %d steps free: max |v| %.2e m/s, drift %.2e m, watchdog \"%s\"\n",
         o.at("floor"), o.at("left"), 10000, rest.v, rest.drift, o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(Stability, SphereInACornerOfTwoWalls) {
  const Outcome o =
      outcome<TypeParam>("corner", [](auto t) { return corner<typename decltype(t)::type>(); });
  EXPECT_EQ(o.verdict, "");
  EXPECT_NEAR(o.at("floor"), 1.0, 1e-9);
  EXPECT_NEAR(o.at("left"), 1.0, 1e-9);
  EXPECT_LT(o.at("v"), 1e-9);
  EXPECT_LT(o.at("drift"), 1e-12);
}

namespace {

// Twelve spheres on the vertices of an icosahedron (they do not touch each other: their centres
// are 1.05 diameters apart) hit a thirteenth at rest, all at v0 and at the same instant.
template <class Space>
Outcome twelve_on_one(double e, double v0) {
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", e, 30, 0)});
  const double r = 1e-3, gap = 2e-5, phi = (1 + std::sqrt(5.0)) / 2;
  s.particles = {validation::ball(r, {0, 0, 0}, {0, 0, 0}, "glass")};
  std::vector<scene::Vec3d> dirs;
  for (double a : {-1.0, 1.0})
    for (double b : {-phi, phi}) {
      dirs.push_back({0, a, b});
      dirs.push_back({a, b, 0});
      dirs.push_back({b, 0, a});
    }
  for (auto d : dirs) {
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& c : d)
      c /= n;
    const double dist = 2 * r + gap;
    s.particles.push_back(validation::ball(r, {dist * d[0], dist * d[1], dist * d[2]},
                                           {-v0 * d[0], -v0 * d[1], -v0 * d[2]}, "glass"));
  }
  s.simulation.duration = 1;
  Watched<Space> run(s);
  const double e0 = run.energy();
  long in_contact = 0;
  run.advance(2000, [&] {
    in_contact += run.dog.last_scan().overlap > 0;
    return true;
  });
  auto v = by_id(run.sim, run.sim.particles().v);
  double lo = 1e300, hi = 0;
  for (int i = 1; i <= 12; ++i) {
    const double sp = std::hypot(v(i, 0), v(i, 1), v(i, 2));
    lo = std::min(lo, sp);
    hi = std::max(hi, sp);
  }
  Outcome o = finish(run);
  o.m["centre_v"] = std::hypot(v(0, 0), v(0, 1), v(0, 2));
  o.m["spread"] = (hi - lo) / hi;
  o.m["e_out"] = hi / v0;
  o.m["energy_ratio"] = run.energy() / e0;
  printf("[ measured ] 12 on 1, e = %.2f, v0 = %g m/s: centre |v| %.2e m/s, outgoing speeds %.6f "
         "v0 (spread %.2e), energy after / before %.6f, deepest overlap %.4f r, watchdog \"%s\"\n",
         e, v0, o.at("centre_v"), o.at("e_out"), o.at("spread"), o.at("energy_ratio"),
         o.at("max_overlap"), o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(Stability, TwelveSpheresHitOneAtOnce) {
  for (double e : {1.0, 0.75}) {
    const Outcome o = outcome<TypeParam>("12 on 1 " + std::to_string(e), [&](auto t) {
      return twelve_on_one<typename decltype(t)::type>(e, 1.0);
    });
    EXPECT_EQ(o.verdict, "") << e;
    EXPECT_LT(o.at("centre_v"), 1e-12) << e; // by symmetry: rounding only
    EXPECT_LT(o.at("spread"), 1e-9) << e;
    if (e == 1.0) {
      EXPECT_NEAR(o.at("energy_ratio"), 1.0, 1e-3);
    } else {
      EXPECT_LT(o.at("energy_ratio"), 0.75);
    }
  }
}

namespace {

// A 6 x 6 x 6 simple cubic lattice of touching spheres (r = 1 mm) filling a closed 12 mm box
// without gravity; the right wall is driven in at v_wall for 0.1 mm (a strain of 0.8%). The
// wall's work sum F . v dt (from the recorded wall loads) must cover what the pack holds, kinetic
// + elastic energy; with e = 1 and no friction it is all still there.
template <class Space>
Outcome wall_into_pack(double e, double v_wall) {
  const double r = 1e-3, l = 12e-3;
  scene::Scene s = validation::empty_scene({validation::glass_material("glass", e, 0, 0)});
  s.walls = validation::box_walls({0, 0, 0}, {l, l, l}, "glass", true);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i)
        s.particles.push_back(
            validation::ball(r, {r + 2 * r * i, r + 2 * r * j, r + 2 * r * k}, {0, 0, 0}, "glass"));
  s.simulation.duration = 1;
  Watched<Space> run(s);
  run.sim.set_wall_velocity(2, {-v_wall, 0, 0});
  const long steps = static_cast<long>(1e-4 / v_wall / run.sim.dt());
  double work = 0, f_max = 0, f_prev = 0;
  run.advance(
      steps,
      [&] {
        const double f = run.sim.wall_loads()[2].force.x; // particles push the wall along +x
        f_max = std::max(f_max, f);
        work += 0.5 * (f + f_prev) * v_wall * run.sim.dt(); // trapezoid over the step
        f_prev = f;
        return true;
      },
      true);
  Outcome o = finish(run);
  o.m["work"] = work;
  o.m["energy"] = run.energy();
  o.m["f_max"] = f_max;
  o.sums.push_back(work);
  printf("[ measured ] wall into a 216-sphere lattice at %g m/s, e = %.2f: wall work %.4e J, "
         "kinetic + elastic %.4e J (ratio %.5f), peak wall force %.3g N, deepest overlap %.4f r, "
         "watchdog \"%s\"\n",
         v_wall, e, work, o.at("energy"), o.at("energy") / work, f_max, o.at("max_overlap"),
         o.verdict.c_str());
  return o;
}

} // namespace

TYPED_TEST(Stability, WallDrivenIntoADensePack) {
  for (double e : {1.0, 0.75}) {
    const Outcome o = outcome<TypeParam>("wall into pack " + std::to_string(e), [&](auto t) {
      return wall_into_pack<typename decltype(t)::type>(e, 1.0);
    });
    EXPECT_EQ(o.verdict, "") << e;
    EXPECT_GT(o.at("f_max"), 0) << e;
    if (e == 1.0) {
      EXPECT_NEAR(o.at("energy"), o.at("work"), 1e-3 * o.at("work")); // measured 1.2e-4
    } else {
      EXPECT_LT(o.at("energy"), o.at("work"));
    }
  }
}

// 20 m/s glass on glass at dt = "auto": ~13 steps in contact, overlap 7% of r.
TYPED_TEST(Stability, HeadOnCollisionAtTwentyMetresPerSecond) {
  const Outcome o = outcome<TypeParam>("head-on 20", [](auto t) {
    return collision_point<typename decltype(t)::type>(0.75, 20.0, 0.2);
  });
  EXPECT_EQ(o.verdict, "");
  EXPECT_NEAR(o.at("e"), 0.75, 0.02 * 0.75);
  EXPECT_LT(o.at("momentum_error"), 1e-12);
  EXPECT_LT(o.at("max_overlap"), 0.1);
}
