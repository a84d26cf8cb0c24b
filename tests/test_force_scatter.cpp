// The half-list force kernel (kernels/force_kernel.hpp) against an O(N^2) evaluation of the
// contact law from both sides of every pair, on a compressed polydisperse cloud with random
// velocities and spins: the reaction added to j (force, friction torque at j's lever, opposite
// rolling moment) must give every particle the force and torque of its full set of contacts.
// Both launches are checked: the slab-coloured one (CPUs, plain adds) and the atomic one (GPUs),
// which must also agree with each other and store the same contact histories.
#include "backends.hpp"
#include "kernels/contact_table.hpp"
#include "kernels/force_dispatch.hpp"
#include "kernels/neighbor_list.hpp"
#include "kernels/particles.hpp"
#include "scene_builders.hpp"
#include "setup/mixing_rules.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace rolldem;

template <class T>
class ForceScatter : public ::testing::Test {};
TYPED_TEST_SUITE(ForceScatter, rolldem::test::Backends, BackendNames);

struct Body {
  Vec3 x, v, w;
  double r, m, inertia;
};

// 10 x 10 x 10 lattice of spacing 2 mm, radii 0.95..1.15 mm (many overlaps), jittered.
std::vector<Body> cloud(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), rad(0.95e-3, 1.15e-3);
  std::vector<Body> b;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        Body p;
        p.r = rad(rng);
        p.x = {2e-3 * i + 0.1e-3 * u(rng), 2e-3 * j + 0.1e-3 * u(rng), 2e-3 * k + 0.1e-3 * u(rng)};
        p.v = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
        p.w = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
        p.m = 2500 * 4.0 / 3.0 * M_PI * p.r * p.r * p.r;
        p.inertia = 0.4 * p.m * p.r * p.r;
        b.push_back(p);
      }
  return b;
}

// Kinematics of contact (a, b) seen from a, as the kernel builds them (first step of a contact:
// no history, the dashpots see the current velocities).
ContactKinematics kinematics(const Body& a, const Body& b) {
  const Vec3 d = b.x - a.x;
  const double dist = norm(d);
  ContactKinematics c{};
  c.n = (1 / dist) * d;
  c.delta = a.r + b.r - dist;
  c.lever = a.r;
  c.r_eff = a.r * b.r / (a.r + b.r);
  c.m_eff = a.m * b.m / (a.m + b.m);
  c.inertia_eff = a.inertia * b.inertia / (a.inertia + b.inertia);
  const double ia = a.inertia + a.m * a.r * a.r, ib = b.inertia + b.m * b.r * b.r;
  c.inertia_roll = ia * ib / (ia + ib);
  c.dv = a.v - b.v;
  c.w_lever = a.r * a.w + b.r * b.w;
  c.w_rel = a.w - b.w;
  c.dv_pred = c.dv;
  c.w_lever_pred = c.w_lever;
  return c;
}

template <class Space, RollingModels Rolling>
void check(scene::RollingModel model) {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  const auto bodies = cloud(11);
  const int n = static_cast<int>(bodies.size());
  scene::Scene sc;
  sc.materials = {test::glass_material("g", 0.75, 30, 20, model)};
  const ContactTable table = build_contact_table(sc);
  const PairParams pp = table.at(0, 0);
  const double dt = 5e-7;

  ParticleViews<Dev> p(n);
  {
    auto x = Kokkos::create_mirror_view(p.x);
    auto v = Kokkos::create_mirror_view(p.v);
    auto w = Kokkos::create_mirror_view(p.omega);
    auto r = Kokkos::create_mirror_view(p.radius);
    auto m = Kokkos::create_mirror_view(p.mass);
    auto im = Kokkos::create_mirror_view(p.inv_mass);
    auto ii = Kokkos::create_mirror_view(p.inv_inertia);
    for (int i = 0; i < n; ++i) {
      const Body& b = bodies[i];
      x(i, 0) = b.x.x, x(i, 1) = b.x.y, x(i, 2) = b.x.z;
      v(i, 0) = b.v.x, v(i, 1) = b.v.y, v(i, 2) = b.v.z;
      w(i, 0) = b.w.x, w(i, 1) = b.w.y, w(i, 2) = b.w.z;
      r(i) = b.r, m(i) = b.m, im(i) = 1 / b.m, ii(i) = 1 / b.inertia;
    }
    Kokkos::deep_copy(p.x, x);
    Kokkos::deep_copy(p.v, v);
    Kokkos::deep_copy(p.omega, w);
    Kokkos::deep_copy(p.radius, r);
    Kokkos::deep_copy(p.mass, m);
    Kokkos::deep_copy(p.inv_mass, im);
    Kokkos::deep_copy(p.inv_inertia, ii);
  }
  NeighborList<Space> nl;
  nl.skin = 0.2e-3;
  nl.rolling_history = Rolling != kNoRolling; // CDT and EPSD keep a rolling spring
  nl.build(p.x, p.radius, n, 1.15e-3);
  Kokkos::View<PairParams*, Dev> pairs("pairs", 1);
  Kokkos::deep_copy(pairs, pp);
  ForceViews<Space> fv{p,
                       nl.cur,
                       Kokkos::View<real** [3], Dev>("ws", n, 0),
                       Kokkos::View<real** [3], Dev>("wsp", n, 0),
                       Kokkos::View<real** [4], Dev>("wl", n, 0),
                       Kokkos::View<unsigned*, Dev>("wt", n),
                       pairs,
                       1,
                       WallSet {},
                       Vec3 { 0, 0, -9.81 },
                       dt,
                       dt,
                       1.0,
                       nl.slabs.order,
                       nl.slabs.slab_offset,
                       nl.slabs.n_slabs,
                       0};

  auto run = [&](bool atomic) {
    Kokkos::deep_copy(p.force, 0);
    Kokkos::deep_copy(p.torque, 0);
    Kokkos::deep_copy(nl.cur.shear, 0);
    if (nl.rolling_history)
      Kokkos::deep_copy(nl.cur.spring, 0);
    if (atomic)
      run_force_kernel<Space, true, true, Rolling, false, false, true>(fv, Space());
    else
      run_force_kernel<Space, true, true, Rolling, false, false, false>(fv, Space());
    Kokkos::fence();
    return std::make_pair(Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.force),
                          Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.torque));
  };
  const auto [fc, tc] = run(false);
  const auto shear_c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  const auto [fa, ta] = run(true);
  const auto shear_a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  for (int k = 0; k < nl.pairs; ++k)
    for (int d = 0; d < 3; ++d)
      ASSERT_EQ(shear_c(k, d), shear_a(k, d)) << "slot " << k;

  // Reference: every ordered pair in contact, from both sides, with the contact law itself.
  double f_scale = 0, t_scale = 0, f_err = 0, t_err = 0, fa_err = 0, ta_err = 0;
  int contacts = 0;
  for (int i = 0; i < n; ++i) {
    Vec3 f = bodies[i].m * Vec3{0, 0, -9.81}, t{0, 0, 0};
    for (int j = 0; j < n; ++j) {
      if (j == i || norm(bodies[j].x - bodies[i].x) >= bodies[i].r + bodies[j].r)
        continue;
      Vec3 sh{0, 0, 0}, sp{0, 0, 0};
      const ContactKinematics c = kinematics(bodies[i], bodies[j]);
      const ContactResult r = contact_force<true, true, Rolling>(pp, c, dt, sh, sp);
      f += r.force;
      t += r.torque(c.lever);
      ++contacts;
    }
    const Vec3 kf{fc(i, 0), fc(i, 1), fc(i, 2)}, kt{tc(i, 0), tc(i, 1), tc(i, 2)};
    const Vec3 af{fa(i, 0), fa(i, 1), fa(i, 2)}, at{ta(i, 0), ta(i, 1), ta(i, 2)};
    f_scale = std::max(f_scale, norm(f));
    t_scale = std::max(t_scale, norm(t));
    f_err = std::max(f_err, norm(kf - f));
    t_err = std::max(t_err, norm(kt - t));
    fa_err = std::max(fa_err, norm(af - kf));
    ta_err = std::max(ta_err, norm(at - kt));
  }
  printf("[ measured ] %d particles, %d contacts (both sides), %d slabs: max |F - F_ref| = %.2e "
         "of %.2e N, |T - T_ref| = %.2e of %.2e N m; atomic vs coloured %.2e N, %.2e N m\n",
         n, contacts, nl.slabs.n_slabs, f_err, f_scale, t_err, t_scale, fa_err, ta_err);
  EXPECT_GT(contacts, 2000);
  EXPECT_GE(nl.slabs.n_slabs, 6);
  // The reference evaluates the kinematics in another order (rounding only).
  EXPECT_LT(f_err, 1e-9 * f_scale);
  EXPECT_LT(t_err, 1e-9 * t_scale);
  EXPECT_LT(fa_err, 1e-12 * f_scale);
  EXPECT_LT(ta_err, 1e-12 * t_scale);
}

} // namespace

TYPED_TEST(ForceScatter, HalfListEqualsAllContactsCdt) {
  check<TypeParam, kCdtBit>(scene::RollingModel::Cdt);
}
TYPED_TEST(ForceScatter, HalfListEqualsAllContactsEpsd) {
  check<TypeParam, kEpsdBit>(scene::RollingModel::Epsd);
}
