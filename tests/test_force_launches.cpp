// The two force launches (kernels/pair_forces.hpp, kernels/particle_forces.hpp) against an
// O(N^2) evaluation of the contact law from both sides of every pair, on a compressed
// polydisperse cloud with random velocities and spins, on a floor (friction, rolling) and against
// a slick side wall (no friction, no rolling: the normal-force path). Every particle must get the
// force and torque of its full set of contacts, gravity included; the histories of pairs apart
// must be zero; the results must be the same bit for bit as Serial's on every backend (the
// sums have one fixed order) and for both pair loops (SIMD lanes, scalar skipping pairs apart);
// and the contact index must list every slot once, in order.
#include "backends.hpp"
#include "kernels/contact_table.hpp"
#include "kernels/force_dispatch.hpp"
#include "kernels/neighbor_list.hpp"
#include "kernels/particles.hpp"
#include "setup/mixing_rules.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace rolldem;

template <class T>
class ForceLaunches : public ::testing::Test {};
TYPED_TEST_SUITE(ForceLaunches, rolldem::test::Backends, BackendNames);

struct Body {
  Vec3 x, v, w;
  double r, m, inertia;
  int material;
};

constexpr double kFloorZ = 0.3e-3, kSideX = 0.3e-3; // the walls cut into the lattice's edges

// 10 x 10 x 10 lattice of spacing 2 mm, radii 0.95..1.15 mm (many overlaps), jittered; with two
// materials, every third particle is of the second.
std::vector<Body> cloud(unsigned seed, int materials) {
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
        p.material = materials > 1 && b.size() % 3 == 2 ? 1 : 0;
        b.push_back(p);
      }
  return b;
}

// Kinematics of contact (a, b) seen from a, from first principles (first step of a contact:
// no history; the dashpots see the current velocities).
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

// Contact of a with a wall (unit normal into the material), or false.
bool wall_kinematics(const Body& a, Vec3 point, Vec3 normal, ContactKinematics& c) {
  const double dist = dot(a.x - point, normal);
  if (dist >= a.r)
    return false;
  c = ContactKinematics{};
  c.n = -normal;
  c.delta = a.r - dist;
  c.lever = a.r;
  c.r_eff = a.r;
  c.m_eff = a.m;
  c.inertia_eff = a.inertia;
  c.inertia_roll = a.inertia + a.m * a.r * a.r;
  c.dv = a.v;
  c.w_lever = a.r * a.w;
  c.w_rel = a.w;
  c.dv_pred = c.dv;
  c.w_lever_pred = c.w_lever;
  return true;
}

// Host copies of what one evaluation produced.
struct Launch {
  std::vector<Vec3> force, torque, shear, spring;
  int slots = 0, contacts = 0, wall_contacts = 0;
};

scene::Scene cloud_scene(scene::RollingModel model, bool two_materials) {
  scene::Scene sc;
  sc.materials = {validation::glass_material("g", 0.75, 30, 20, model),
                  validation::glass_material("slick", 0.9, 0, 0)};
  if (two_materials) { // the second particle material: EPSD with the first, as an override
    sc.materials.push_back(validation::glass_material("h", 0.6, 20, 10, scene::RollingModel::Epsd));
    scene::Interaction in;
    in.materials = {"g", "h"};
    in.rolling_model = scene::RollingModel::Epsd;
    sc.interactions = {in};
  }
  scene::Interaction slick; // the side wall: frictionless and rolling-free against everything
  slick.materials = {"g", "slick"};
  slick.friction_angle_deg = 0;
  slick.rolling_angle_deg = 0;
  sc.interactions.push_back(slick);
  if (two_materials) {
    slick.materials = {"h", "slick"};
    sc.interactions.push_back(slick);
  }
  return sc;
}

// Material index of a body's material in cloud_scene: g = 0, slick = 1 (walls), h = 2.
int material_index(const Body& b) {
  return b.material == 0 ? 0 : 2;
}

template <class Space, RollingModels Rolling>
Launch launch(const std::vector<Body>& bodies, const ContactTable& table, double dt,
              int materials_in_cloud, bool vector_lanes) {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  const int n = static_cast<int>(bodies.size());
  ParticleViews<Dev> p(n);
  {
    auto h = p.create_mirror_view();
    for (int i = 0; i < n; ++i) {
      const Body& b = bodies[i];
      store3(h.x, i, b.x);
      store3(h.v, i, b.v);
      store3(h.omega, i, b.w);
      h.radius(i) = b.r, h.mass(i) = b.m, h.inv_mass(i) = 1 / b.m, h.inv_inertia(i) = 1 / b.inertia;
      h.material(i) = material_index(b);
    }
    for_each_particle_field([](const char*, auto& v, const auto& m) { Kokkos::deep_copy(v, m); }, p,
                            h);
  }
  NeighborList<Space> nl;
  nl.skin = 0.2e-3;
  nl.rolling_history = Rolling != kNoRolling; // CDT and EPSD keep a rolling spring
  nl.build(p.x, p.radius, n, 1.15e-3);
  Kokkos::View<PairParams*, Dev> pairs("pairs", table.pairs.size());
  {
    auto h = Kokkos::create_mirror_view(pairs);
    for (size_t k = 0; k < table.pairs.size(); ++k)
      h(k) = table.pairs[k];
    Kokkos::deep_copy(pairs, h);
  }
  WallSet walls;
  walls.n = 2;
  walls.w[0] = WallParams{{0, 0, kFloorZ}, {0, 0, 1}, {0, 0, 0}, 0}; // rough floor: material g
  walls.w[1] = WallParams{{kSideX, 0, 0}, {1, 0, 0}, {0, 0, 0}, 1};  // slick side wall
  const unsigned tangential = tangential_walls(table, walls);
  EXPECT_EQ(tangential, 1u) << "the floor is rough, the side wall slick";
  SlotResults<Space> slot;
  slot.allocate(nl.capacity, true, nl.rolling_history);
  Kokkos::View<unsigned*, Dev> near("near", n);
  mark_near_walls(p, walls, nl.skin, near, Space());
  PairStateView<Dev> state("state", n);
  pack_pair_state(state, p, p.v, p.omega, Space());
  ForceViews<Space> fv{p,
                       state,
                       nl.cur,
                       nl.index,
                       slot,
                       nl.pairs,
                       nl.pairs,
                       p.material,
                       vector_lanes,
                       Kokkos::View<real** [3], Dev>("ws", n, walls.n),
                       Kokkos::View<real** [3], Dev>("wsp", nl.rolling_history ? n : 0, walls.n),
                       Kokkos::View<real** [4], Dev>("wl", n, walls.n),
                       Kokkos::View<unsigned*, Dev>("wt", n),
                       near,
                       tangential,
                       pairs,
                       table.n_materials,
                       materials_in_cloud == 1 ? 0 : -1,
                       walls,
                       Vec3{0, 0, -9.81},
                       StepConstants::of(dt, dt),
                       false,
                       0.5 * dt,
                       1.0,
                       false,
                       dt,
                       nl.x_build};
  // Histories start at zero; stale values in slots of pairs apart must be cleared.
  Kokkos::deep_copy(nl.cur.shear, 1.0);
  if (nl.rolling_history)
    Kokkos::deep_copy(nl.cur.spring, 1.0);
  // A rebuild keeps histories of pairs still listed: zero those in contact, as at first touch.
  {
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
    auto nbr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.neighbors);
    auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
    auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
    for (int i = 0; i < n; ++i)
      for (int k = off(i); k < off(i) + cnt(i); ++k) {
        const int j = nbr(k);
        if (norm(bodies[j].x - bodies[i].x) < bodies[i].r + bodies[j].r)
          for (int d = 0; d < 3; ++d) {
            sh(k, d) = 0;
            if (nl.rolling_history)
              sp(k, d) = 0;
          }
      }
    Kokkos::deep_copy(nl.cur.shear, sh);
    Kokkos::deep_copy(nl.cur.spring, sp);
  }
  pick_force_kernel<Space>(features_of(table), false)(fv, Space());
  Kokkos::fence();

  Launch out;
  out.slots = nl.pairs;
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.force);
  auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.torque);
  for (int i = 0; i < n; ++i) {
    out.force.push_back(load3(f, i));
    out.torque.push_back(load3(t, i));
  }
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
  auto own = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.owner);
  auto nbr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.neighbors);
  for (int k = 0; k < nl.pairs; ++k) {
    out.shear.push_back(load3(sh, k));
    out.spring.push_back(nl.rolling_history ? load3(sp, k) : Vec3{0, 0, 0});
    const Body &a = bodies[own(k)], &b = bodies[nbr(k)];
    const bool touch = norm(b.x - a.x) < a.r + b.r;
    out.contacts += touch;
    if (!touch) { // apart: histories cleared
      EXPECT_EQ(norm(out.shear.back()), 0) << "slot " << k;
      EXPECT_EQ(norm(out.spring.back()), 0) << "slot " << k;
    }
  }
  // The contact index: every slot once in its neighbour's column, ascending; owners match rows.
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
  auto coff = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.col_offset);
  auto cs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.col_slot);
  std::vector<int> seen(nl.pairs, 0);
  for (int i = 0; i < n; ++i) {
    for (int k = off(i); k < off(i) + cnt(i); ++k)
      EXPECT_EQ(own(k), i);
    for (int c = coff(i); c < coff(i + 1); ++c) {
      EXPECT_EQ(nbr(cs(c)), i);
      if (c > coff(i)) {
        EXPECT_LT(cs(c - 1), cs(c)) << "column " << i << " ascending";
      }
      ++seen.at(cs(c));
    }
  }
  EXPECT_EQ(coff(n), nl.pairs);
  EXPECT_EQ(seen, std::vector<int>(nl.pairs, 1)) << "every slot in exactly one column";
  return out;
}

template <class Space, RollingModels Rolling>
void check(scene::RollingModel model, bool two_materials) {
  const auto bodies = cloud(11, two_materials ? 2 : 1);
  const int n = static_cast<int>(bodies.size());
  const ContactTable table = build_contact_table(cloud_scene(model, two_materials));
  const double dt = 5e-7;
  const int materials = two_materials ? 2 : 1; // one: the single-pair-type path
  const Launch got = launch<Space, Rolling>(bodies, table, dt, materials, true);
  const Launch serial = launch<Kokkos::Serial, Rolling>(bodies, table, dt, materials, true);
  // The scalar loop that skips pairs apart: the same bits as the SIMD lanes.
  const Launch scalar = launch<Space, Rolling>(bodies, table, dt, materials, false);

  // Reference: every ordered pair in contact, from both sides, with the contact law itself.
  const Vec3 floor_p{0, 0, kFloorZ}, floor_n{0, 0, 1}, side_p{kSideX, 0, 0}, side_n{1, 0, 0};
  double f_scale = 0, t_scale = 0, f_err = 0, t_err = 0;
  int contacts = 0, wall_contacts[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    Vec3 f = bodies[i].m * Vec3{0, 0, -9.81}, t{0, 0, 0};
    const int mi = material_index(bodies[i]);
    for (int j = 0; j < n; ++j) {
      if (j == i || norm(bodies[j].x - bodies[i].x) >= bodies[i].r + bodies[j].r)
        continue;
      Vec3 sh{0, 0, 0}, sp{0, 0, 0};
      const ContactKinematics c = kinematics(bodies[i], bodies[j]);
      const PairParams& pp = table.at(mi, material_index(bodies[j]));
      const ContactResult r = contact_force<true, true, Rolling>(pp, c, dt, sh, sp);
      f += r.force;
      t += r.torque(c.lever);
      ++contacts;
    }
    ContactKinematics c;
    Vec3 sh{0, 0, 0}, sp{0, 0, 0};
    if (wall_kinematics(bodies[i], floor_p, floor_n, c)) {
      const ContactResult r = contact_force<true, true, Rolling>(table.at(mi, 0), c, dt, sh, sp);
      f += r.force;
      t += r.torque(c.lever);
      ++wall_contacts[0];
    }
    sh = sp = Vec3{0, 0, 0};
    if (wall_kinematics(bodies[i], side_p, side_n, c)) { // the full law: the kernel's short
      const ContactResult r = contact_force<true, true, Rolling>(table.at(mi, 1), c, dt, sh, sp);
      f += r.force; // path must give the same force
      t += r.torque(c.lever);
      ++wall_contacts[1];
    }
    f_scale = std::max(f_scale, norm(f));
    t_scale = std::max(t_scale, norm(t));
    f_err = std::max(f_err, norm(got.force[i] - f));
    t_err = std::max(t_err, norm(got.torque[i] - t));
  }
  printf("[ measured ] %d particles, %d slots, %d contacts (both sides), %d + %d wall contacts: "
         "max |F - F_ref| = %.2e of %.2e N, |T - T_ref| = %.2e of %.2e N m\n",
         n, got.slots, contacts, wall_contacts[0], wall_contacts[1], f_err, f_scale, t_err,
         t_scale);
  EXPECT_GT(contacts, 2000);
  EXPECT_EQ(2 * got.contacts, contacts);
  EXPECT_GT(got.slots, got.contacts) << "the list must hold pairs apart too (the skin)";
  EXPECT_GT(wall_contacts[0], 20);
  EXPECT_GT(wall_contacts[1], 20);
  // The reference evaluates the kinematics in another order (rounding only).
  EXPECT_LT(f_err, 1e-9 * f_scale);
  EXPECT_LT(t_err, 1e-9 * t_scale);
  // Bit for bit as Serial, and the scalar loop as the SIMD lanes.
  for (const Launch* other : {&serial, &scalar}) {
    const char* what = other == &serial ? "Serial" : "scalar loop";
    for (int i = 0; i < n; ++i)
      for (auto [a, b] : {std::make_pair(got.force[i], other->force[i]),
                          std::make_pair(got.torque[i], other->torque[i])}) {
        ASSERT_EQ(a.x, b.x) << what << ", particle " << i;
        ASSERT_EQ(a.y, b.y) << what << ", particle " << i;
        ASSERT_EQ(a.z, b.z) << what << ", particle " << i;
      }
    for (int k = 0; k < got.slots; ++k)
      for (auto [a, b] : {std::make_pair(got.shear[k], other->shear[k]),
                          std::make_pair(got.spring[k], other->spring[k])}) {
        ASSERT_EQ(a.x, b.x) << what << ", slot " << k;
        ASSERT_EQ(a.y, b.y) << what << ", slot " << k;
        ASSERT_EQ(a.z, b.z) << what << ", slot " << k;
      }
  }
}

} // namespace

TYPED_TEST(ForceLaunches, EqualAllContactsCdt) {
  check<TypeParam, kCdtBit>(scene::RollingModel::Cdt, false);
}
TYPED_TEST(ForceLaunches, EqualAllContactsEpsd) {
  check<TypeParam, kEpsdBit>(scene::RollingModel::Epsd, false);
}
// Two particle materials (per-pair parameters) and both rolling models in one instantiation.
TYPED_TEST(ForceLaunches, EqualAllContactsMixedModels) {
  check<TypeParam, kCdtAndEpsd>(scene::RollingModel::Cdt, true);
}
