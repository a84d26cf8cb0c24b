// Paper Fig. 1 through Simulation (scene and exact solution: rolling_sphere.hpp) at the default
// step dt = 0.2 Rayleigh time. Rolling resistance psi = 5, 15, 25 deg, CDT (eq. 5) and EPSD.
//
// The DEM sphere differs from it only by the contact's elasticity (overlap ~6e-7 m, tangential
// and rolling springs of ~1e-8 m / 1e-4 rad), i.e. ~1e-5 relative: the stopping distance must
// match to 0.1 %, the stopping time (resolved to one step, 1e-5 s, and defined by a 1e-6 m/s
// threshold) to 0.5 %.
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "scene/scene.hpp"
#include "setup/simulation_config.hpp"
#include "validate/rolling_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation::fig1;

struct Track {
  double t_roll = -1, t_stop = -1, t_rest = -1;
  double x_rest = 0, x_final = 0;
  double max_slip_rolling = 0; // |v - w r| during the rolling phase
  double max_v_rest = 0, max_w_rest = 0, max_drift_rest = 0;
  long rest_steps = 0;
};

// Time after the stop before "at rest" is checked. The tangential spring's oscillation decays in
// ~1 ms (e = 0.75, period ~0.7 ms): 10 ms. CDT's stick spring holds the spin nearly still, so the
// stop leaves the sphere rocking on the tangential spring alone, which decays in ~3 ms (measured:
// 7e-4 -> 2.5e-5 m/s over 10 ms): 30 ms. EPSD adds the rocking mode of the rolling spring,
// w_r = sqrt(k_r / I_r) with k_r = 2.25 S_n mu_r^2 r^2, I_r = I + m r^2 = 1.4 m r^2, damped at
// eta_r = 0.3 of critical: envelope time 1/(eta_r w_r) (6 ms at psi = 5); wait 10 of them.
double settle_time(double psi_deg, scene::RollingModel model) {
  double settle = model == scene::RollingModel::Cdt ? 0.03 : 0.01;
  if (model == scene::RollingModel::Epsd) {
    const double mu_r = std::tan(psi_deg * kDeg);
    const double s_n = 2 * (1 / (2 * (1 - kNu * kNu) / kE)) * std::sqrt(kR * kDeltaEq);
    const double k_r = 2.25 * s_n * mu_r * mu_r * kR * kR;
    const double w_r = std::sqrt(k_r / (1.4 * kMass * kR * kR));
    settle = std::max(settle, 10 / (0.3 * w_r));
  }
  return settle;
}

// Runs until every sphere has been at rest (past its settle time) for rest_steps[i] steps.
template <class Space>
std::vector<Track> run_fig1(const std::vector<double>& psis, scene::RollingModel model,
                            const std::vector<long>& rest_steps, std::string* kernel = nullptr) {
  Simulation<Space> sim(simulation_config(fig1_scene(psis, model)));
  if (kernel)
    *kernel = sim.kernel_name();
  const int n = static_cast<int>(psis.size());
  std::vector<Exact> ex;
  for (double p : psis)
    ex.push_back(exact(p));
  std::vector<Track> tr(n);
  for (long k = 1; k < 2000000; ++k) {
    sim.step();
    const double t = sim.time();
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().x);
    auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
    auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().omega);
    bool all = true;
    const auto index = sim.index_of_ids(); // spatial sorting may renumber the spheres
    for (int k_id = 0; k_id < n; ++k_id) {
      const int i = index[k_id];
      Track& s = tr[k_id];
      const double settle = settle_time(psis[k_id], model);
      const double slip = v(i, 0) - w(i, 1) * kR;
      if (s.t_roll < 0 && std::fabs(slip) < 1e-4)
        s.t_roll = t;
      if (s.t_stop < 0 && s.t_roll > 0 && v(i, 0) <= 1e-6)
        s.t_stop = t;
      if (s.t_roll > 0 && s.t_stop < 0 && t > s.t_roll + settle && t < ex[k_id].t_stop - settle)
        s.max_slip_rolling = std::max(s.max_slip_rolling, std::fabs(slip));
      if (s.t_stop > 0 && s.t_rest < 0 && t >= s.t_stop + settle) {
        s.t_rest = t;
        s.x_rest = x(i, 0);
      }
      if (s.t_rest > 0) {
        const double vv = std::sqrt(v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
        const double ww = std::sqrt(w(i, 0) * w(i, 0) + w(i, 1) * w(i, 1) + w(i, 2) * w(i, 2));
        s.max_v_rest = std::max(s.max_v_rest, vv);
        s.max_w_rest = std::max(s.max_w_rest, ww);
        s.max_drift_rest = std::max(s.max_drift_rest, std::fabs(x(i, 0) - s.x_rest));
        ++s.rest_steps;
      }
      s.x_final = x(i, 0);
      all = all && s.rest_steps >= rest_steps[k_id];
    }
    if (all)
      break;
  }
  return tr;
}

void check_fig1(const std::vector<double>& psis, const std::vector<Track>& tr, const char* model) {
  for (size_t i = 0; i < psis.size(); ++i) {
    const Exact e = exact(psis[i]);
    const Track& s = tr[i];
    ASSERT_GT(s.t_rest, 0) << model << " psi " << psis[i] << ": never came to rest";
    const double dist = s.x_final; // started at x = 0
    printf("[ measured ] %s psi=%2.0f: s = %.6f m (exact %.6f, rel err %+.2e), t_stop = %.5f s "
           "(exact %.5f, rel err %+.2e), t_roll rel err %+.2e, max |v - wr| rolling %.2e m/s, "
           "at rest for %ld steps: max |v| %.2e m/s, |w| %.2e rad/s, drift %.2e m\n",
           model, psis[i], dist, e.s, dist / e.s - 1, s.t_stop, e.t_stop, s.t_stop / e.t_stop - 1,
           s.t_roll / e.t1 - 1, s.max_slip_rolling, s.rest_steps, s.max_v_rest, s.max_w_rest,
           s.max_drift_rest);
    EXPECT_NEAR(dist, e.s, 1e-3 * e.s) << model << " psi " << psis[i];
    EXPECT_NEAR(s.t_stop, e.t_stop, 5e-3 * e.t_stop) << model << " psi " << psis[i];
    EXPECT_NEAR(s.t_roll, e.t1, 5e-3 * e.t1) << model << " psi " << psis[i];
    // Rolling without slip once the tangential spring has settled (1e-5 of v1).
    EXPECT_LT(s.max_slip_rolling, 1e-5) << model << " psi " << psis[i];
    // At rest, and staying there.
    EXPECT_LT(s.max_v_rest, 1e-5) << model << " psi " << psis[i];
    EXPECT_LT(s.max_w_rest, 1e-3) << model << " psi " << psis[i];
    EXPECT_LT(s.max_drift_rest, 1e-6) << model << " psi " << psis[i];
  }
  // Larger psi stops sooner (Fig. 1).
  for (size_t i = 1; i < psis.size(); ++i)
    EXPECT_LT(tr[i].x_final, tr[i - 1].x_final);
}

template <class T>
class RollingSphere : public ::testing::Test {};
TYPED_TEST_SUITE(RollingSphere, rolldem::test::Backends, BackendNames);

const std::vector<double> kPsis = {5, 15, 25};
// Steps at rest: 1e5 for psi = 15 and 25; psi = 5 stops last (~1.17 s, 1.2e5 steps), so 2e4
// there keeps the run short.
const std::vector<long> kRestSteps = {20000, 100000, 100000};

} // namespace

TYPED_TEST(RollingSphere, CdtStopsAtTheExactDistance) {
  std::string kernel;
  const auto tr = run_fig1<TypeParam>(kPsis, scene::RollingModel::Cdt, kRestSteps, &kernel);
  EXPECT_NE(kernel.find("rolling=cdt"), std::string::npos) << kernel;
  check_fig1(kPsis, tr, "cdt ");
}

TYPED_TEST(RollingSphere, EpsdStopsAtTheExactDistance) {
  std::string kernel;
  const auto tr = run_fig1<TypeParam>(kPsis, scene::RollingModel::Epsd, kRestSteps, &kernel);
  EXPECT_NE(kernel.find("rolling=epsd"), std::string::npos) << kernel;
  check_fig1(kPsis, tr, "epsd");
}

TYPED_TEST(RollingSphere, WithoutRollingResistanceItEndsRollingAtFiveSevenths) {
  // psi = 0: friction spins the sphere up until v = w r. Contact forces act at the contact
  // point with lever r, so I w_y + m r v_x is conserved exactly by both half-kicks (to rounding);
  // once the tangential spring has settled (decay ~1 ms, here 0.15 s later, e^-100), v = w r
  // gives v = v0 / (1 + 2/5) = 5/7 v0, independent of the friction details. The sphere does not
  // slow down afterwards.
  scene::Scene s = fig1_scene({0}, scene::RollingModel::Cdt);
  Simulation<TypeParam> sim(simulation_config(s));
  EXPECT_NE(sim.kernel_name().find("rolling=none"), std::string::npos) << sim.kernel_name();
  const double t_slide = kV0 / (3.5 * kMu * kG); // 0.0505 s
  double max_dev = 0;
  while (sim.time() < t_slide + 0.15) {
    sim.step();
    if (sim.time() > t_slide + 0.05) {
      auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
      max_dev = std::max(max_dev, std::fabs(v(0, 0) - 5.0 / 7.0 * kV0));
    }
  }
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().v);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().omega);
  printf("[ measured ] psi=0: v = %.12f (5/7 = %.12f), w r = %.12f, max |v - 5/7| over the last "
         "0.1 s %.2e\n",
         v(0, 0), 5.0 / 7.0, w(0, 1) * kR, max_dev);
  // Rounding over ~2e4 steps: 1e-10 relative is generous.
  EXPECT_NEAR(v(0, 0), 5.0 / 7.0 * kV0, 1e-10);
  EXPECT_NEAR(w(0, 1) * kR, 5.0 / 7.0 * kV0, 1e-10);
  EXPECT_LT(max_dev, 1e-10);
}
