// The contact law of kernels/contact_law.hpp, called directly on every backend: Hertz normal
// force and its damping, Coulomb-capped Mindlin tangential spring, history rotation, CDT and
// EPSD rolling resistance, and the antisymmetry of a pair seen from both sides.
//
// Tolerances: the reference values below are the same closed forms evaluated on the host in a
// different order of operations, so they agree to rounding; 1e-13 relative (~500 ulp) is far
// below any modelling error (a wrong factor, power or sign shows up at O(1)). Where the design
// promises bitwise identity (antisymmetry) the test compares with ==.
#include "backends.hpp"
#include "kernels/contact_law.hpp"
#include "kernels/contact_table.hpp"
#include "kernels/restitution.hpp"
#include "scene/scene.hpp"
#include "setup/mixing_rules.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace rolldem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
constexpr double kRound = 1e-13; // relative rounding tolerance, see the header comment

struct Outcome {
  ContactResult r;
  Vec3 shear;
  Vec3 spring;
  Vec3 torque; // total torque on body i about its centre
};

// Runs contact_force<F, D, R> on `Space` for every kinematics entry (one thread each).
template <class Space, bool F, bool D, RollingModels R>
std::vector<Outcome> evaluate(const PairParams& p, const std::vector<ContactKinematics>& kin,
                              double dt, const std::vector<Vec3>& shear,
                              const std::vector<Vec3>& spring) {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  const int n = static_cast<int>(kin.size());
  Kokkos::View<ContactKinematics*, Dev> k("kin", n);
  Kokkos::View<Vec3*, Dev> sh("shear", n), sp("spring", n);
  Kokkos::View<Outcome*, Dev> out("out", n);
  auto kh = Kokkos::create_mirror_view(k);
  auto shh = Kokkos::create_mirror_view(sh);
  auto sph = Kokkos::create_mirror_view(sp);
  for (int i = 0; i < n; ++i) {
    kh(i) = kin[i];
    shh(i) = shear[i];
    sph(i) = spring[i];
  }
  Kokkos::deep_copy(k, kh);
  Kokkos::deep_copy(sh, shh);
  Kokkos::deep_copy(sp, sph);
  Kokkos::parallel_for(
      "test::contact_force", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(const int i) {
        Vec3 s = sh(i), r = sp(i);
        const ContactResult c = contact_force<F, D, R>(p, k(i), dt, s, r);
        out(i) = Outcome{c, s, r, c.torque(k(i).lever)};
      });
  Kokkos::fence();
  auto oh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  std::vector<Outcome> res(n);
  for (int i = 0; i < n; ++i)
    res[i] = oh(i);
  return res;
}

template <class Space, bool F, bool D, RollingModels R>
Outcome evaluate1(const PairParams& p, const ContactKinematics& kin, double dt,
                  Vec3 shear = {0, 0, 0}, Vec3 spring = {0, 0, 0}) {
  return evaluate<Space, F, D, R>(p, {kin}, dt, {shear}, {spring})[0];
}

Vec3 unit(Vec3 a) {
  return (1 / norm(a)) * a;
}
double rel(double a, double b) {
  return std::fabs(a - b) / std::fabs(b);
}
double rel(Vec3 a, Vec3 b) {
  return norm(a - b) / norm(b);
}

// Two different materials (and hence a genuinely mixed E*, G*).
scene::Material material_a(scene::RollingModel model = scene::RollingModel::Cdt) {
  scene::Material m;
  m.name = "a";
  m.density = 2500;
  m.youngs_modulus = 3e9;
  m.poisson_ratio = 0.25;
  m.restitution = 0.75;
  m.friction_angle_deg = 30;
  m.rolling_angle_deg = 10;
  m.rolling_model = model;
  m.rolling_damping_ratio = 0.3;
  return m;
}
scene::Material material_b(scene::RollingModel model = scene::RollingModel::Cdt) {
  scene::Material m;
  m.name = "b";
  m.density = 2700;
  m.youngs_modulus = 70e9;
  m.poisson_ratio = 0.3;
  m.restitution = 0.9;
  m.friction_angle_deg = 20;
  m.rolling_angle_deg = 20;
  m.rolling_model = model;
  m.rolling_damping_ratio = 0.5;
  return m;
}

PairParams mixed_pair(scene::RollingModel model = scene::RollingModel::Cdt) {
  scene::Scene s;
  s.source = "test";
  s.materials = {material_a(model), material_b(model)};
  return build_contact_table(s).at(0, 1);
}

struct Body {
  Vec3 x, v, w;
  double r, m;
  double inertia() const { return 0.4 * m * r * r; }
};

Body sphere(double r, double rho, Vec3 x, Vec3 v = {0, 0, 0}, Vec3 w = {0, 0, 0}) {
  return {x, v, w, r, rho * 4.0 / 3.0 * kPi * r * r * r};
}

// The kinematics of the contact as seen from a, built exactly as ForceKernel builds it.
ContactKinematics pair_kinematics(const Body& a, const Body& b) {
  ContactKinematics c{};
  const Vec3 d = b.x - a.x;
  const double rsum = a.r + b.r;
  const double dist = std::sqrt(dot(d, d));
  c.n = (1 / dist) * d;
  c.delta = rsum - dist;
  c.lever = a.r;
  c.r_eff = a.r * b.r / rsum;
  c.m_eff = a.m * b.m / (a.m + b.m);
  const double ia = a.inertia(), ib = b.inertia();
  c.inertia_eff = ia * ib / (ia + ib);
  const double aa = ia + a.m * a.r * a.r, ab = ib + b.m * b.r * b.r;
  c.inertia_roll = aa * ab / (aa + ab);
  c.dv = a.v - b.v;
  c.w_lever = a.r * a.w + b.r * b.w;
  c.w_rel = a.w - b.w;
  c.dv_pred = c.dv; // no previous force: the predicted velocities equal the half-step ones
  c.w_lever_pred = c.w_lever;
  return c;
}

// A pair of spheres of radii 1 and 2 mm (materials a, b) overlapping by delta along n.
constexpr double kRa = 1e-3, kRb = 2e-3;
std::pair<Body, Body> overlapping_pair(double delta, Vec3 n) {
  const Body a = sphere(kRa, 2500, {0.01, -0.02, 0.03});
  Body b = sphere(kRb, 2700, a.x + (kRa + kRb - delta) * n);
  return {a, b};
}

// Independent reference values of the pair a-b (from the material constants, not the table).
struct Reference {
  double e_star, g_star, r_star, r_roll;
};
Reference reference() {
  const auto a = material_a(), b = material_b();
  Reference r;
  r.e_star = 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                  (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  // Mindlin: 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 with G = E / (2 (1 + nu)).
  const double ga = a.youngs_modulus / (2 * (1 + a.poisson_ratio));
  const double gb = b.youngs_modulus / (2 * (1 + b.poisson_ratio));
  r.g_star = 1 / ((2 - a.poisson_ratio) / ga + (2 - b.poisson_ratio) / gb);
  r.r_star = 1 / (1 / kRa + 1 / kRb);
  r.r_roll = 1 / (1 / kRa + 1 / kRb); // paper eq. (5): 1/r_ij = 1/r_i + 1/r_j
  return r;
}

double hertz(const Reference& ref, double delta) {
  return 4.0 / 3.0 * ref.e_star * std::sqrt(ref.r_star) * std::pow(delta, 1.5);
}

// Two unit vectors spanning the tangent plane of n.
std::pair<Vec3, Vec3> tangent_basis(Vec3 n) {
  const Vec3 helper = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 t1 = unit(cross(n, helper));
  return {t1, cross(n, t1)};
}

template <class T>
class ContactLaw : public ::testing::Test {};
TYPED_TEST_SUITE(ContactLaw, rolldem::test::Backends, BackendNames);

} // namespace

TYPED_TEST(ContactLaw, TableMixesTwoMaterials) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  EXPECT_LT(rel(p.e_star, ref.e_star), kRound);
  EXPECT_LT(rel(p.g_star, ref.g_star), kRound);
  EXPECT_EQ(p.gamma_n, damping_for_restitution(0.5 * (0.75 + 0.9)));
  EXPECT_LT(rel(p.mu, 0.5 * (std::tan(30 * kDeg) + std::tan(20 * kDeg))), kRound);
  EXPECT_LT(rel(p.mu_r, 0.5 * (std::tan(10 * kDeg) + std::tan(20 * kDeg))), kRound);
  EXPECT_EQ(p.rolling, RollingModel::Cdt);
  // The table is symmetric.
  scene::Scene s;
  s.source = "test";
  s.materials = {material_a(), material_b()};
  const ContactTable t = build_contact_table(s);
  EXPECT_EQ(t.at(1, 0).e_star, t.at(0, 1).e_star);
  EXPECT_EQ(t.at(1, 0).g_star, t.at(0, 1).g_star);
  EXPECT_EQ(t.at(1, 0).mu_r, t.at(0, 1).mu_r);
}

TYPED_TEST(ContactLaw, HertzNormalForce) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  std::vector<ContactKinematics> kin;
  const std::vector<double> deltas = {1e-8, 1e-7, 1e-6, 1e-5, 5e-5};
  const Vec3 n = unit({0.3, -0.5, 0.8});
  for (double d : deltas) {
    auto [a, b] = overlapping_pair(d, n);
    kin.push_back(pair_kinematics(a, b));
  }
  std::vector<Vec3> zero(kin.size(), Vec3{0, 0, 0});
  const auto out = evaluate<TypeParam, false, false, kNoRolling>(p, kin, 1e-7, zero, zero);
  for (size_t k = 0; k < kin.size(); ++k) {
    // Geometry of the constructed pair is itself only good to rounding of the positions.
    const double d = kin[k].delta;
    ASSERT_LT(rel(d, deltas[k]), 1e-6);
    EXPECT_LT(rel(kin[k].r_eff, ref.r_star), kRound);
    const double fn = hertz(ref, d);
    EXPECT_LT(rel(out[k].r.fn, fn), kRound) << "delta " << d;
    // The force on i pushes i away from j: -F_n n.
    EXPECT_LT(rel(out[k].r.force, (-fn) * kin[k].n), kRound) << "delta " << d;
    EXPECT_EQ(out[k].torque.x, 0.0);
    EXPECT_EQ(out[k].torque.y, 0.0);
    EXPECT_EQ(out[k].torque.z, 0.0);
  }
  // delta^{3/2}: eight times the overlap gives 8^{3/2} = 22.6 times the force.
  EXPECT_LT(rel(hertz(ref, 8e-6) / hertz(ref, 1e-6), std::pow(8.0, 1.5)), kRound);
}

TYPED_TEST(ContactLaw, NormalDampingAndNoAttraction) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  ASSERT_GT(p.gamma_n, 0);
  const double delta = 1e-5;
  const Vec3 n = unit({-0.2, 0.9, 0.4});
  const auto [t1, t2] = tangent_basis(n);
  // Normal relative velocities v_n = (v_i - v_j).n (> 0: approaching); the tangential parts of the
  // velocity must not enter the normal force.
  const std::vector<double> vns = {0.3, 0.02, -0.05, -1e3};
  std::vector<ContactKinematics> kin;
  for (double vn : vns) {
    auto [a, b] = overlapping_pair(delta, n);
    a.v = vn * n + 0.7 * t1 - 0.4 * t2;
    kin.push_back(pair_kinematics(a, b));
  }
  std::vector<Vec3> zero(kin.size(), Vec3{0, 0, 0});
  const auto out = evaluate<TypeParam, false, true, kNoRolling>(p, kin, 1e-7, zero, zero);
  for (size_t k = 0; k < vns.size(); ++k) {
    const double d = kin[k].delta;
    const double s_n = 2 * ref.e_star * std::sqrt(ref.r_star * d);
    const double m_star = kin[k].m_eff;
    const double fn = hertz(ref, d) + p.gamma_n * std::sqrt(m_star * s_n) * vns[k];
    if (fn > 0) {
      // Cancellation between the elastic and damping parts costs a few digits at most here
      // (|damping| < 0.1 |elastic|).
      EXPECT_LT(rel(out[k].r.fn, fn), kRound) << "v_n " << vns[k];
      EXPECT_LT(rel(out[k].r.force, (-fn) * kin[k].n), kRound) << "v_n " << vns[k];
    } else {
      // Large separating velocity: the force is clamped at exactly zero, never attractive.
      EXPECT_EQ(out[k].r.fn, 0.0);
      EXPECT_EQ(norm(out[k].r.force), 0.0);
    }
  }
  EXPECT_LE(hertz(ref, delta) +
                p.gamma_n *
                    std::sqrt(kin[3].m_eff * 2 * ref.e_star * std::sqrt(ref.r_star * delta)) *
                    vns[3],
            0.0)
      << "the last case must exercise the clamp";

  // The clamp also leaves no tangential force and no rolling moment (both are bounded by F_n).
  auto [a, b] = overlapping_pair(delta, n);
  a.v = -1e3 * n + 0.7 * t1;
  a.w = {100, -50, 30};
  const ContactKinematics c = pair_kinematics(a, b);
  const Vec3 xi = 1e-6 * t1;
  const Outcome cdt = evaluate1<TypeParam, true, true, kCdtBit>(p, c, 1e-7, xi);
  const Outcome epsd = evaluate1<TypeParam, true, true, kEpsdBit>(p, c, 1e-7, xi, 1e-4 * t2);
  for (const Outcome& o : {cdt, epsd}) {
    EXPECT_EQ(o.r.fn, 0.0);
    EXPECT_EQ(norm(o.r.force), 0.0);
    EXPECT_EQ(norm(o.torque), 0.0);
  }
}

TYPED_TEST(ContactLaw, TangentialSpringBelowTheCap) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  const double delta = 1e-5;
  const Vec3 n = unit({0.1, 0.2, -0.97});
  const auto [t1, t2] = tangent_basis(n);
  auto [a, b] = overlapping_pair(delta, n);
  const ContactKinematics c = pair_kinematics(a, b);
  const double s_t = 8 * ref.g_star * std::sqrt(ref.r_star * c.delta);
  const double fn = hertz(ref, c.delta);
  const Vec3 xi = (0.2 * p.mu * fn / s_t) * unit(0.6 * t1 - 0.8 * t2); // 20 % of the cap
  const Outcome o = evaluate1<TypeParam, true, false, kNoRolling>(p, c, 1e-7, xi);
  EXPECT_LT(rel(o.shear, xi), kRound); // at rest: the spring is unchanged
  const Vec3 ft = (-s_t) * xi;
  EXPECT_LT(rel(o.r.force - (-fn) * c.n, ft), 1e-11); // (normal part subtracted: |ft| ~ 0.1 fn)
  EXPECT_LT(rel(o.r.force, (-fn) * c.n + ft), kRound);
  EXPECT_LT(rel(o.torque, cross(kRa * c.n, ft)), kRound);

  // The spring integrates the tangential velocity of the contact point, from rigid-body
  // kinematics: v_i + w_i x (r_i n) - (v_j + w_j x (-r_j n)), projected into the plane.
  a.v = {0.3, -0.1, 0.2};
  b.v = {-0.1, 0.05, 0.4};
  a.w = {20, -10, 5};
  b.w = {-3, 8, 12};
  const ContactKinematics cm = pair_kinematics(a, b);
  const double dt = 1e-9; // keeps dt |v_t| s_t below the cap
  const Outcome om = evaluate1<TypeParam, true, false, kNoRolling>(p, cm, dt, xi);
  const Vec3 vc = (a.v + cross(a.w, kRa * n)) - (b.v + cross(b.w, (-kRb) * n));
  const Vec3 vt = vc - dot(vc, n) * n;
  const Vec3 xi1 = xi + dt * vt;
  ASSERT_LT(s_t * norm(xi1), p.mu * fn);
  EXPECT_LT(rel(om.shear, xi1), 1e-10); // n of the constructed pair is good to ~1e-13 only
  EXPECT_LT(rel(om.r.force - (-fn) * cm.n, (-s_t) * xi1), 1e-10);

  // A sphere rolling without slip on a wall (n = -z, lever r, w = v/r about y) does not load
  // the spring at all.
  ContactKinematics w{};
  w.n = {0, 0, -1};
  w.delta = 1e-6;
  w.lever = w.r_eff = 0.01;
  w.m_eff = 0.01;
  w.inertia_eff = 4e-7;
  w.dv = {0.8, 0, 0};
  w.w_lever = 0.01 * Vec3{0, 0.8 / 0.01, 0};
  w.dv_pred = w.dv;
  w.w_lever_pred = w.w_lever;
  const Outcome ow = evaluate1<TypeParam, true, true, kNoRolling>(p, w, 1e-5);
  EXPECT_LT(norm(ow.shear), 1e-15 * 0.8 * 1e-5); // a few ulp of v, times dt
  EXPECT_LT(std::fabs(ow.r.force.x), 1e-12 * ow.r.fn);
}

TYPED_TEST(ContactLaw, CoulombCap) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  const double delta = 1e-5;
  const Vec3 n = unit({0.5, -0.5, 0.7});
  const auto [t1, t2] = tangent_basis(n);
  auto [a, b] = overlapping_pair(delta, n);
  const Vec3 slip = 2.0 * unit(0.8 * t1 + 0.6 * t2);
  a.v = slip + 0.01 * n; // sliding (plus a little approach: damping must stay in F_n)
  const ContactKinematics c = pair_kinematics(a, b);
  const double s_t = 8 * ref.g_star * std::sqrt(ref.r_star * c.delta);
  const double dt = 1e-4; // dt |v_t| s_t = 2e-4 * 4e5 N/m >> mu F_n ~ 1.6 N
  // The tangential velocity seen by the law is the slip (up to rounding of n).
  const Vec3 vt = c.dv - dot(c.dv, c.n) * c.n;

  // Without damping.
  {
    const Outcome o = evaluate1<TypeParam, true, false, kNoRolling>(p, c, dt);
    const double fn = hertz(ref, c.delta);
    ASSERT_GT(s_t * dt * norm(vt), 10 * p.mu * fn);
    EXPECT_LT(rel(o.r.fn, fn), kRound);
    const Vec3 ft = o.r.force + o.r.fn * c.n;
    EXPECT_LT(rel(norm(ft), p.mu * fn), 1e-12);         // |F_t| = tan(phi) F_n
    EXPECT_LT(dot(ft, unit(vt)) / norm(ft) + 1, 1e-14); // opposite to the slip
    EXPECT_LT(std::fabs(dot(ft, c.n)), 1e-12 * norm(ft));
    // The stored spring reproduces the capped force ...
    EXPECT_LT(rel((-s_t) * o.shear, ft), kRound);
    // ... so that the next step (no more slip) starts exactly at the cap, still opposite to it.
    ContactKinematics still = c;
    still.dv = {0, 0, 0};
    const Outcome o2 = evaluate1<TypeParam, true, false, kNoRolling>(p, still, dt, o.shear);
    const Vec3 ft2 = o2.r.force + o2.r.fn * c.n;
    EXPECT_LT(rel(ft2, ft), 1e-12);
    // Repeated sliding in the same direction keeps |F_t| at the cap (no growth of the spring).
    const Outcome o3 = evaluate1<TypeParam, true, false, kNoRolling>(p, c, dt, o.shear);
    EXPECT_LT(rel(o3.shear, o.shear), 1e-12);
    // Reversing the slip reverses the force in one (large) step.
    ContactKinematics back = c;
    back.dv = (-1.0) * c.dv;
    const Outcome o4 = evaluate1<TypeParam, true, false, kNoRolling>(p, back, dt, o.shear);
    const Vec3 ft4 = o4.r.force + o4.r.fn * c.n;
    EXPECT_LT(rel(norm(ft4), p.mu * o4.r.fn), 1e-12);
    EXPECT_GT(dot(ft4, unit(vt)) / norm(ft4), 1 - 1e-12);
  }
  // With damping: F_t = -S_t xi - gamma_n sqrt(m* S_t) v_t before the cap; capped the same way,
  // and the spring is reset so that -S_t xi + f_damp = capped F_t.
  {
    const Outcome o = evaluate1<TypeParam, true, true, kNoRolling>(p, c, dt);
    const double s_n = 2 * ref.e_star * std::sqrt(ref.r_star * c.delta);
    const double fn = hertz(ref, c.delta) + p.gamma_n * std::sqrt(c.m_eff * s_n) * dot(c.dv, c.n);
    EXPECT_LT(rel(o.r.fn, fn), kRound);
    const Vec3 ft = o.r.force + o.r.fn * c.n;
    EXPECT_LT(rel(norm(ft), p.mu * fn), 1e-12);
    EXPECT_LT(dot(ft, unit(vt)) / norm(ft) + 1, 1e-14);
    const Vec3 f_damp = (-p.gamma_n * std::sqrt(c.m_eff * s_t)) * vt;
    EXPECT_LT(rel((-s_t) * o.shear + f_damp, ft), 1e-12);
  }
}

TYPED_TEST(ContactLaw, HistoryRotatesIntoTheNewTangentPlane) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  // Direct: rotate_into_plane keeps the length and removes the normal component.
  {
    const Vec3 h{3e-7, -1e-7, 2e-7};
    const Vec3 n = unit({1, 2, 2});
    const Vec3 r = rotate_into_plane(h, n);
    EXPECT_LT(rel(norm(r), norm(h)), kRound);
    EXPECT_LT(std::fabs(dot(r, n)), kRound * norm(h));
    EXPECT_GT(dot(r, h), 0);
    // Entirely normal (exactly representable case): nothing survives. (For a generic n the
    // projection of h || n leaves rounding noise, which is then rescaled to |h|: a 90-degree
    // turn within one step has no defined tangential direction, as in LIGGGHTS.)
    const Vec3 z = rotate_into_plane(Vec3{0, 0, 2.5e-7}, Vec3{0, 0, 1});
    EXPECT_EQ(norm(z), 0.0);
    const Vec3 o = rotate_into_plane(Vec3{0, 0, 0}, n);
    EXPECT_EQ(norm(o), 0.0);
  }
  // Through the contact law: the pair turns rigidly about y in 90 steps of 0.5 deg (45 deg in
  // all), nothing slides. A spring along x (perpendicular to the axis) must follow the rotation
  // exactly: xi_k = |xi| (cos theta_k, 0, -sin theta_k), since projecting and restoring the
  // length is the exact rotation for a vector perpendicular to the axis. rotate_into_plane takes
  // the length factor 1/sqrt(1 - q), q = (h.n)^2/|h|^2 = sin^2(0.5 deg) = 7.6e-5, from a series
  // documented to err by < q^3 per call: after k steps the error bound is k q^3 (+ rounding).
  // (A real step turns a contact by |w| dt < 1e-3 rad, q < 1e-6, where this is < 1e-18.)
  const double s0 = 1e-8; // below the cap: s_t s0 ~ 1e-3 N << mu F_n
  Vec3 xi{s0, 0, 0};
  const double dtheta = 0.5 * kDeg;
  const double q = std::sin(dtheta) * std::sin(dtheta);
  for (int k = 1; k <= 90; ++k) {
    const double tol = k * q * q * q + 1e-13;
    const double th = k * dtheta;
    const Vec3 n{std::sin(th), 0, std::cos(th)};
    auto [a, b] = overlapping_pair(1e-5, n);
    const ContactKinematics c = pair_kinematics(a, b);
    const Outcome o = evaluate1<TypeParam, true, false, kNoRolling>(p, c, 1e-7, xi);
    xi = o.shear;
    const Vec3 expect{s0 * std::cos(th), 0, -s0 * std::sin(th)};
    ASSERT_LT(rel(xi, expect), tol) << "step " << k;
    ASSERT_LT(rel(norm(xi), s0), tol) << "step " << k;
    ASSERT_LT(std::fabs(dot(xi, c.n)), 1e-13 * s0) << "step " << k;
    const double s_t = 8 * ref.g_star * std::sqrt(ref.r_star * c.delta);
    ASSERT_LT(rel(o.r.force + o.r.fn * c.n, (-s_t) * expect), 1e-10) << "step " << k;
  }
  // One large turn of 60 deg with a component along the axis: projection then rescaling,
  // xi' = |xi| (s1 cos^2, s2, -s1 sin cos) / sqrt(s1^2 cos^2 + s2^2).
  {
    const double s1 = 2e-8, s2 = 1e-8, th = 60 * kDeg;
    const Vec3 n{std::sin(th), 0, std::cos(th)};
    auto [a, b] = overlapping_pair(1e-5, n);
    const ContactKinematics c = pair_kinematics(a, b);
    const Outcome o = evaluate1<TypeParam, true, false, kNoRolling>(p, c, 1e-7, {s1, s2, 0});
    const double cs = std::cos(th), sn = std::sin(th);
    const double scale = std::sqrt(s1 * s1 + s2 * s2) / std::sqrt(s1 * s1 * cs * cs + s2 * s2);
    const Vec3 expect = scale * Vec3{s1 * cs * cs, s2, -s1 * sn * cs};
    EXPECT_LT(rel(o.shear, expect), 1e-12);
  }
  // The EPSD rolling spring is rotated the same way (no rolling velocity: only the rotation).
  {
    PairParams pe = mixed_pair(scene::RollingModel::Epsd);
    pe.rolling_damping = 0;
    const double th = 30 * kDeg;
    const Vec3 n{std::sin(th), 0, std::cos(th)};
    auto [a, b] = overlapping_pair(1e-5, n);
    const ContactKinematics c = pair_kinematics(a, b);
    const double m0 = 1e-7; // below the plastic limit mu_r r_ij F_n ~ 1e-4 N m
    const Outcome o = evaluate1<TypeParam, false, false, kEpsdBit>(pe, c, 1e-7, {}, {m0, 0, 0});
    const Vec3 expect{m0 * std::cos(th), 0, -m0 * std::sin(th)};
    EXPECT_LT(rel(o.spring, expect), 1e-12);
    EXPECT_LT(rel(o.torque, expect), 1e-12);
  }
}

TYPED_TEST(ContactLaw, CdtMoment) {
  const PairParams p = mixed_pair();
  const Reference ref = reference();
  const double dt = 1e-6;
  const Vec3 n = unit({0.2, 0.3, 0.9});
  auto [a, b] = overlapping_pair(1e-5, n);
  const ContactKinematics base = pair_kinematics(a, b);
  const double fn = hertz(ref, base.delta);
  const double m_plastic = p.mu_r * ref.r_roll * fn;
  const double i_eff = 1 / (1 / a.inertia() + 1 / b.inertia());
  const double k_r = i_eff / (25 * dt * dt); // CDT's stick spring: 5 steps per radian
  const double c_r = p.rolling_damping * 2 * std::sqrt(i_eff * k_r);
  EXPECT_LT(rel(base.inertia_eff, i_eff), kRound);

  // Rolling: paper eq. (5), M = -w_rel/|w_rel| tan(psi) r_ij F_n, from the first step on.
  {
    ContactKinematics c = base;
    c.w_rel = {3e4, -2e4, 5e4}; // includes a twist component along n: eq. (5) uses all of w
    ASSERT_GT(k_r * dt * norm(c.w_rel), 10 * m_plastic);
    const Outcome o = evaluate1<TypeParam, false, false, kCdtBit>(p, c, dt);
    EXPECT_LT(rel(o.torque, (-m_plastic / norm(c.w_rel)) * c.w_rel), kRound);
    EXPECT_LT(rel(norm(o.torque), p.mu_r * ref.r_roll * o.r.fn), kRound);
    EXPECT_LT(rel(o.spring, o.torque), kRound); // the spring sits on the cap
  }
  // At rest with an unloaded spring: exactly no moment. With a loaded one: the spring's moment,
  // held without any rotation (the stick state the viscous CDT lacked).
  {
    ContactKinematics c = base;
    c.w_rel = {0, 0, 0};
    const Outcome o = evaluate1<TypeParam, false, false, kCdtBit>(p, c, dt);
    EXPECT_EQ(norm(o.torque), 0.0);
    const Vec3 held = (0.7 * m_plastic) * unit({1, -2, 0.5});
    const Outcome h = evaluate1<TypeParam, false, false, kCdtBit>(p, c, dt, {}, held);
    EXPECT_EQ(norm(h.torque - held), 0.0);
    EXPECT_EQ(norm(h.spring - held), 0.0);
  }
  // A random sample over 14 decades of |w_rel| and all directions, from an unloaded spring:
  //   elastic: M = -(k_r dt + c_r) w, capped at mu_r r_ij F_n (plastic: along -w), M . w <= 0.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1), lg(-7, 7);
  std::vector<ContactKinematics> kin;
  for (int k = 0; k < 2000; ++k) {
    Vec3 dir{u(rng), u(rng), u(rng)};
    if (norm(dir) < 1e-3)
      dir = {1, 0, 0};
    ContactKinematics c = base;
    c.w_rel = std::pow(10.0, lg(rng)) * unit(dir);
    kin.push_back(c);
  }
  std::vector<Vec3> zero(kin.size(), Vec3{0, 0, 0});
  const auto out = evaluate<TypeParam, false, false, kCdtBit>(p, kin, dt, zero, zero);
  int elastic = 0, plastic = 0;
  for (size_t k = 0; k < kin.size(); ++k) {
    const Vec3 w = kin[k].w_rel, m = out[k].torque;
    const double expect = std::fmin(m_plastic, (k_r * dt + c_r) * norm(w));
    (expect < m_plastic ? elastic : plastic)++;
    ASSERT_LT(rel(m, (-expect / norm(w)) * w), 1e-12) << "|w| " << norm(w);
    ASSERT_LE(dot(m, w), 0.0) << "|w| " << norm(w);
    const double spring = std::fmin(m_plastic, k_r * dt * norm(w));
    ASSERT_LT(rel(out[k].spring, (-spring / norm(w)) * w), 1e-12) << "|w| " << norm(w);
  }
  EXPECT_GT(elastic, 100); // both regimes are sampled
  EXPECT_GT(plastic, 100);
  // Unloading from the cap is elastic: reversing the spin for one step takes k_r dt |w| off the
  // spring, and the dashpot (on again below the cap) adds its part.
  {
    ContactKinematics c = base;
    c.w_rel = 0.05 * m_plastic / (k_r * dt) * unit({1, 1, 0});
    const Vec3 capped = (-m_plastic) * unit(c.w_rel);
    ContactKinematics back = c;
    back.w_rel = (-1.0) * c.w_rel;
    const Outcome o = evaluate1<TypeParam, false, false, kCdtBit>(p, back, dt, {}, capped);
    const Vec3 spring1 = capped + (-k_r * dt) * back.w_rel;
    EXPECT_LT(rel(o.spring, spring1), 1e-12);
    EXPECT_LT(rel(o.torque, spring1 + (-c_r) * back.w_rel), 1e-12);
    EXPECT_NEAR(norm(o.spring), 0.95 * m_plastic, 1e-12 * m_plastic);
  }
}

struct RotorRun {
  double theta, w, torque;
};

// The rotor of the next test on the device: `steps` steps of w += dt (T + M) / I, theta += dt w
// with M the contact's rolling moment. A free function: nvcc refuses a KOKKOS_LAMBDA inside a
// test body (a private member function of gtest's class).
template <class Space>
RotorRun cdt_rotor(const PairParams& p, const ContactKinematics& c, double inertia, double t_ext,
                   double dt, long steps) {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  Kokkos::View<RotorRun*, Dev> out("out", 1);
  Kokkos::parallel_for(
      "test::cdt_rotor", Kokkos::RangePolicy<Space>(0, 1), KOKKOS_LAMBDA(int) {
        ContactKinematics k = c;
        Vec3 shear{0, 0, 0}, spring{0, 0, 0};
        double w = 0, theta = 0, m = 0;
        for (long i = 0; i < steps; ++i) {
          k.w_rel = {0, w, 0};
          const ContactResult r = contact_force<false, false, kCdtBit>(p, k, dt, shear, spring);
          m = r.rolling.y;
          w += dt * (t_ext + m) / inertia;
          theta += dt * w;
        }
        out(0) = RotorRun{theta, w, m};
      });
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  return h(0);
}

// One sphere on a fixed plane under a steady external torque T about a tangent axis, its spin
// integrated with the contact's rolling moment (as the integrator does: w += dt (T + M) / I,
// theta += dt w), on the device:
//  - T = 0.6 of the limit: the sphere turns by the spring's T / k_r (k_r = I / (25 dt^2)) and
//    stops, at dt and at dt / 2 (the viscous CDT crept on at w = T dt / I forever, so its angle
//    grew with time, the faster the larger dt);
//  - T = 1.5 of the limit: it rolls with the angular acceleration (T - limit) / I of eq. (5).
TYPED_TEST(ContactLaw, CdtHoldsASubLimitTorqueWithoutCreep) {
  using Space = TypeParam;
  const PairParams p = mixed_pair();
  const Body s = sphere(kRa, 2500, {0, 0, 0});
  ContactKinematics c{};
  c.n = {0, 0, -1};
  c.delta = 2e-8;
  c.lever = c.r_eff = s.r;
  c.m_eff = s.m;
  c.inertia_eff = s.inertia();
  c.inertia_roll = s.inertia() + s.m * s.r * s.r;
  // Material a on a wall of material b: F_n and the limit of that contact.
  const Outcome rest = evaluate1<Space, false, false, kCdtBit>(p, c, 1e-7);
  const double m_plastic = p.mu_r * s.r * rest.r.fn;

  using Run = RotorRun;
  auto run = [&](double load, double dt, long steps) {
    return cdt_rotor<Space>(p, c, s.inertia(), load * m_plastic, dt, steps);
  };
  const double dt = 1e-7;
  const long hold = 20000; // 20,000 steps: ~640 rocking periods, ~150 decay times
  for (const auto& [h, step] :
       {std::pair{run(0.6, dt, hold), dt}, std::pair{run(0.6, dt / 2, 2 * hold), dt / 2},
        std::pair{run(0.6, dt, 2 * hold), dt}}) {
    const double theta_spring = 0.6 * m_plastic * 25 * step * step / s.inertia();
    EXPECT_LT(rel(h.theta, theta_spring), 1e-9) << "dt " << step;
    EXPECT_LT(std::fabs(h.w) * 5 * step, 1e-9 * theta_spring) << "dt " << step;
    EXPECT_LT(rel(-h.torque, 0.6 * m_plastic), 1e-9) << "dt " << step;
    // For scale: the viscous CDT would have crept by T dt / I_eff per unit time, here
    EXPECT_GT(0.6 * m_plastic * step / s.inertia() * (hold * dt), 100 * theta_spring);
  }
  // Rolling: once the spring is on the cap (within a few steps), the spin grows at exactly
  // (T - limit) / I.
  const Run r1 = run(1.5, dt, 1000), r2 = run(1.5, dt, 2000);
  EXPECT_LT(rel((r2.w - r1.w) / (1000 * dt), 0.5 * m_plastic / s.inertia()), 1e-9);
  EXPECT_LT(rel(-r2.torque, m_plastic), 1e-12);
}

TYPED_TEST(ContactLaw, EpsdMoment) {
  PairParams p = mixed_pair(scene::RollingModel::Epsd);
  ASSERT_EQ(p.rolling, RollingModel::Epsd);
  const Reference ref = reference();
  const double dt = 1e-7;
  const Vec3 n = unit({1, 2, 2});
  const auto [t1, t2] = tangent_basis(n);
  auto [a, b] = overlapping_pair(1e-5, n);
  ContactKinematics base = pair_kinematics(a, b);
  const double d = base.delta;
  const double fn = hertz(ref, d);
  const double s_n = 2 * ref.e_star * std::sqrt(ref.r_star * d);
  const double k_r = 2.25 * s_n * p.mu_r * p.mu_r * ref.r_roll * ref.r_roll;
  const double m_plastic = p.mu_r * ref.r_roll * fn;
  const Vec3 w_roll = 5.0 * unit(0.6 * t1 + 0.8 * t2); // rad/s, in the tangent plane
  const double twist = 800;                            // rad/s along n: must be ignored

  // Elastic build-up without damping: M = -k_r (theta) with theta = N dt w_roll.
  p.rolling_damping = 0;
  ContactKinematics c = base;
  c.w_rel = w_roll + twist * n;
  ContactKinematics c0 = base;
  c0.w_rel = w_roll;
  Vec3 spring{0, 0, 0}, spring0{0, 0, 0};
  const int n_el = 20;
  ASSERT_LT(k_r * n_el * dt * norm(w_roll), 0.5 * m_plastic);
  for (int k = 1; k <= n_el; ++k) {
    const Outcome o = evaluate1<TypeParam, false, false, kEpsdBit>(p, c, dt, {}, spring);
    const Outcome o0 = evaluate1<TypeParam, false, false, kEpsdBit>(p, c0, dt, {}, spring0);
    spring = o.spring;
    spring0 = o0.spring;
    const Vec3 expect = (-k_r * k * dt) * w_roll;
    ASSERT_LT(rel(o.torque, expect), 1e-12) << "step " << k;
    ASSERT_LT(rel(o.torque, o0.torque), 1e-12) << "twist changed the moment, step " << k;
  }
  // Saturation: keep rolling until the spring would be 3x the limit: |M| = mu_r r_ij F_n
  // opposite to the rolling, and it stays there (perfectly plastic).
  // (30 steps of a larger dt: the spring increment is k_r dt w_roll, linear in dt.)
  const double dt_sat = 3 * m_plastic / (30 * k_r * norm(w_roll));
  Outcome o{};
  for (int k = 0; k < 30; ++k) {
    o = evaluate1<TypeParam, false, false, kEpsdBit>(p, c, dt_sat, {}, spring);
    spring = o.spring;
  }
  EXPECT_LT(rel(norm(o.torque), m_plastic), kRound);
  EXPECT_LT(dot(o.torque, unit(w_roll)) / norm(o.torque) + 1, 1e-12);
  // Unloading from the limit is elastic again: reversing the rolling for one step reduces the
  // moment by k_r dt |w| (here a tenth of the limit).
  {
    ContactKinematics back = c;
    back.w_rel = (-1.0) * w_roll;
    const Outcome u = evaluate1<TypeParam, false, false, kEpsdBit>(p, back, dt_sat, {}, spring);
    EXPECT_LT(rel(norm(u.torque), m_plastic - k_r * dt_sat * norm(w_roll)), 1e-12);
  }
  // Damping: in the elastic range M = spring - eta_r 2 sqrt(I_r k_r) w_roll; at the plastic limit
  // the dashpot is off, so |M| is exactly the limit even with eta_r > 0.
  p.rolling_damping = 0.3;
  {
    const Vec3 small = (0.3 * m_plastic / norm(w_roll)) * (-1.0 * w_roll); // a loaded spring
    const Outcome e = evaluate1<TypeParam, false, false, kEpsdBit>(p, c, dt, {}, small);
    const Vec3 spring1 = small + (-k_r * dt) * w_roll;
    const double c_r = 0.3 * 2 * std::sqrt(base.inertia_roll * k_r);
    EXPECT_LT(rel(e.spring, spring1), 1e-12);
    EXPECT_LT(rel(e.torque, spring1 + (-c_r) * w_roll), 1e-12);
    const Outcome s = evaluate1<TypeParam, false, false, kEpsdBit>(p, c, dt, {}, spring);
    EXPECT_LT(rel(norm(s.torque), m_plastic), kRound);
    EXPECT_LT(rel(s.torque, s.spring), kRound);
  }
  // I_r of the pair: 1/I_r = 1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2) (moment about the contact).
  const double ia = a.inertia() + a.m * kRa * kRa, ib = b.inertia() + b.m * kRb * kRb;
  EXPECT_LT(rel(base.inertia_roll, 1 / (1 / ia + 1 / ib)), kRound);
}

TYPED_TEST(ContactLaw, MixedPolicyFollowsThePairsModel) {
  const PairParams cdt = mixed_pair(scene::RollingModel::Cdt);
  const PairParams epsd = mixed_pair(scene::RollingModel::Epsd);
  PairParams none = cdt;
  none.rolling = RollingModel::None;
  auto [a, b] = overlapping_pair(1e-5, unit({0, 1, 1}));
  a.w = {10, 20, -30};
  const ContactKinematics c = pair_kinematics(a, b);
  const double dt = 1e-6;
  const Vec3 spring{1e-6, 0, 0};
  const auto mc = evaluate1<TypeParam, true, true, kCdtAndEpsd>(cdt, c, dt, {}, spring);
  const auto rc = evaluate1<TypeParam, true, true, kCdtBit>(cdt, c, dt, {}, spring);
  const auto me = evaluate1<TypeParam, true, true, kCdtAndEpsd>(epsd, c, dt, {}, spring);
  const auto re = evaluate1<TypeParam, true, true, kEpsdBit>(epsd, c, dt, {}, spring);
  const auto mn = evaluate1<TypeParam, true, true, kCdtAndEpsd>(none, c, dt, {}, spring);
  const auto rn = evaluate1<TypeParam, true, true, kNoRolling>(none, c, dt, {}, spring);
  // Bitwise on what the kernel stores: the rolling moment and the friction direction.
  EXPECT_EQ(norm(mc.r.rolling - rc.r.rolling), 0.0);
  EXPECT_EQ(norm(me.r.rolling - re.r.rolling), 0.0);
  EXPECT_EQ(norm(me.spring - re.spring), 0.0);
  EXPECT_EQ(norm(mn.r.rolling - rn.r.rolling), 0.0);
  EXPECT_GT(norm(rc.r.rolling), 0.0);
}

// The same contact computed from j's side (n -> -n, bodies swapped, history negated) gives the
// negated force bit for bit, the same F_n, the negated histories, and the torques of the same
// tangential force applied at j's lever plus the negated rolling moment.
TYPED_TEST(ContactLaw, AntisymmetryOfAPair) {
  const PairParams pc = mixed_pair(scene::RollingModel::Cdt);
  const PairParams pe = mixed_pair(scene::RollingModel::Epsd);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rv = [&](double s) { return Vec3{s * u(rng), s * u(rng), s * u(rng)}; };
  std::vector<ContactKinematics> from_i, from_j;
  std::vector<Vec3> sh_i, sh_j, sp_i, sp_j;
  std::vector<std::pair<Body, Body>> bodies;
  for (int k = 0; k < 200; ++k) {
    const Vec3 n = unit(rv(1));
    // Overlaps 1e-7 .. 3e-6 m; every third contact slides, the others stick.
    auto [a, b] = overlapping_pair(std::pow(10.0, -7 + 0.75 * (u(rng) + 1)), n);
    const bool slide = k % 3 == 0;
    const double scale = slide ? 1e-3 : 1e-9;
    a.v = rv(slide ? 1 : 1e-3);
    b.v = rv(slide ? 1 : 1e-3);
    a.w = rv(slide ? 200 : 0.1);
    b.w = rv(slide ? 200 : 0.1);
    const Vec3 xi = rv(scale), ms = rv(scale * 1e-2);
    from_i.push_back(pair_kinematics(a, b));
    from_j.push_back(pair_kinematics(b, a));
    sh_i.push_back(xi);
    sh_j.push_back(-xi);
    sp_i.push_back(ms);
    sp_j.push_back(-ms);
    bodies.push_back({a, b});
  }
  const double dt = 2e-7;
  const auto ci = evaluate<TypeParam, true, true, kCdtBit>(pc, from_i, dt, sh_i, sp_i);
  const auto cj = evaluate<TypeParam, true, true, kCdtBit>(pc, from_j, dt, sh_j, sp_j);
  const auto ei = evaluate<TypeParam, true, true, kEpsdBit>(pe, from_i, dt, sh_i, sp_i);
  const auto ej = evaluate<TypeParam, true, true, kEpsdBit>(pe, from_j, dt, sh_j, sp_j);
  const auto fi = evaluate<TypeParam, true, true, kNoRolling>(pc, from_i, dt, sh_i, sp_i);
  const auto fj = evaluate<TypeParam, true, true, kNoRolling>(pc, from_j, dt, sh_j, sp_j);
  int sliding = 0;
  for (size_t k = 0; k < from_i.size(); ++k) {
    const double ri = bodies[k].first.r, rj = bodies[k].second.r;
    const std::pair<const Outcome*, const Outcome*> cases[] = {
        {&ci[k], &cj[k]}, {&ei[k], &ej[k]}, {&fi[k], &fj[k]}};
    for (const auto& [oi, oj] : cases) {
      // Bitwise: force, normal force, tangential and rolling histories.
      ASSERT_EQ(oj->r.fn, oi->r.fn) << k;
      ASSERT_EQ(oj->r.force.x, -oi->r.force.x) << k;
      ASSERT_EQ(oj->r.force.y, -oi->r.force.y) << k;
      ASSERT_EQ(oj->r.force.z, -oi->r.force.z) << k;
      ASSERT_EQ(oj->shear.x, -oi->shear.x) << k;
      ASSERT_EQ(oj->shear.y, -oi->shear.y) << k;
      ASSERT_EQ(oj->shear.z, -oi->shear.z) << k;
      ASSERT_EQ(oj->spring.x, -oi->spring.x) << k;
      ASSERT_EQ(oj->spring.y, -oi->spring.y) << k;
      ASSERT_EQ(oj->spring.z, -oi->spring.z) << k;
    }
    // Torques: the friction torque is r n x F_t on i and r_j (-n) x (-F_t) on j (same sense);
    // the rolling moment is an internal couple, M_j = -M_i.
    const Vec3 n = from_i[k].n;
    const Vec3 ft = fi[k].r.force + fi[k].r.fn * n;
    const double tscale = ri * norm(fi[k].r.force) + 1e-300;
    EXPECT_LT(norm(fi[k].torque - cross(ri * n, ft)), 1e-13 * tscale) << k;
    EXPECT_LT(norm(fj[k].torque - cross(rj * n, ft)), 1e-13 * tscale * rj / ri) << k;
    for (const auto& [oi, oj] : {std::pair{&ci[k], &cj[k]}, std::pair{&ei[k], &ej[k]}}) {
      const Vec3 mi = oi->torque - fi[k].torque; // rolling part (same F_t as without rolling)
      const Vec3 mj = oj->torque - fj[k].torque;
      EXPECT_LT(norm(mi + mj), 1e-12 * (norm(mi) + tscale)) << k;
    }
    if (norm(ft) > (1 - 1e-9) * pc.mu * fi[k].r.fn)
      ++sliding;
  }
  EXPECT_GT(sliding, 20); // both sliding and sticking contacts are in the sample
  EXPECT_LT(sliding, 190);
}
