// Binned profiles (kernels/profiles.hpp) on every backend, from synthetic states written into
// Views (the kernel reads Views, not a Simulation):
// - four spheres with known velocities across two bins, two of them cut by the bin boundary, and
//   one known contact force, against a hand computation (cap volumes by pi h^2 (3r - h) / 3,
//   not by the kernel's formula);
// - the sum rules: over the bins, the solid volume is the spheres' volume, the mass and momentum
//   the totals, and V_bin x contact stress the whole Love-Weber sum, with bins thinner than the
//   spheres;
// - periodic boxes: a pair across a face (along the profile's axis and across it, and with a
//   sphere past the face as between list builds) gives the contact stress of the same pair
//   inside; a sphere cut by a periodic face counts its cap on the other side;
// - through Simulation (its list's image codes and slot forces, as app/profiles_output.hpp reads
//   them): a touching pair straddling a periodic face has the profiles of the same pair inside;
// - Serial and the other backends give the same bits.
#include "backends.hpp"
#include "kernels/profiles.hpp"
#include "kernels/simulation.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace {

using namespace rolldem;

template <class T>
class Profiles : public ::testing::Test {};
TYPED_TEST_SUITE(Profiles, rolldem::test::Backends, BackendNames);

constexpr double kPi = 3.14159265358979323846;

struct Ball {
  double x[3], r, m, v[3];
};
struct Slot {
  int i, j;
  double f[3];                                 // contact force on i
  unsigned char image = PeriodicBox::kNoShift; // partner's image
};

// The state as Views of Exec's memory space, and the kernel's sums.
template <class Exec>
std::vector<ProfileBinSums> sums_of(const ProfileBins& bins, const std::vector<Ball>& balls,
                                    const std::vector<Slot>& slots) {
  using mem = typename Exec::memory_space;
  const int n = static_cast<int>(balls.size()), ns = static_cast<int>(slots.size());
  Kokkos::View<double*[3], mem> x("x", n), v("v", n);
  Kokkos::View<double*, mem> m("m", n), r("r", n);
  Kokkos::View<int*, mem> owner("owner", ns), nb("nb", ns);
  Kokkos::View<unsigned char*, mem> image("image", bins.box.any() ? ns : 0);
  Kokkos::View<double* [3], Kokkos::LayoutLeft, mem> f("f", ns);
  auto hx = Kokkos::create_mirror_view(x), hv = Kokkos::create_mirror_view(v);
  auto hm = Kokkos::create_mirror_view(m), hr = Kokkos::create_mirror_view(r);
  auto ho = Kokkos::create_mirror_view(owner), hn = Kokkos::create_mirror_view(nb);
  auto hi = Kokkos::create_mirror_view(image);
  auto hf = Kokkos::create_mirror_view(f);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      hx(i, d) = balls[i].x[d];
      hv(i, d) = balls[i].v[d];
    }
    hm(i) = balls[i].m;
    hr(i) = balls[i].r;
  }
  for (int k = 0; k < ns; ++k) {
    ho(k) = slots[k].i;
    hn(k) = slots[k].j;
    if (bins.box.any())
      hi(k) = slots[k].image;
    for (int d = 0; d < 3; ++d)
      hf(k, d) = slots[k].f[d];
  }
  Kokkos::deep_copy(x, hx);
  Kokkos::deep_copy(v, hv);
  Kokkos::deep_copy(m, hm);
  Kokkos::deep_copy(r, hr);
  Kokkos::deep_copy(owner, ho);
  Kokkos::deep_copy(nb, hn);
  Kokkos::deep_copy(image, hi);
  Kokkos::deep_copy(f, hf);
  return profile_sums(bins, x, v, m, r, n, owner, nb, image, f, ns);
}

template <class Exec>
std::vector<ProfileRow> rows_of(const ProfileBins& bins, const std::vector<Ball>& balls,
                                const std::vector<Slot>& slots) {
  const auto sums = sums_of<Exec>(bins, balls, slots);
  std::vector<ProfileRow> rows;
  for (int b = 0; b < bins.bins; ++b)
    rows.push_back(profile_row(bins, b, sums[b]));
  return rows;
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}
double cap_volume(double r, double h) {
  return kPi * h * h * (3 * r - h) / 3;
}

constexpr int kA[9] = {0, 1, 2, 0, 0, 1, 1, 2, 2}, kB[9] = {0, 1, 2, 1, 2, 2, 0, 0, 1};

// Two bins of height 1 along z, cross-section 0.5 m^2.
ProfileBins two_bins() {
  ProfileBins b;
  b.axis = 2;
  b.bins = 2;
  b.lo = 0;
  b.hi = 2;
  b.cross_section = 0.5;
  return b;
}

TYPED_TEST(Profiles, FourSpheresAndOneContactAgainstAHandComputation) {
  const ProfileBins bins = two_bins();
  const std::vector<Ball> balls = {
      {{0.3, 0.2, 0.5}, 0.25, 2, {1, 0, 0}}, // wholly in bin 0
      {{0.6, 0.1, 1.0}, 0.2, 1, {0, 2, 0}},  // halved by the boundary z = 1
      {{0.4, 0.4, 1.1}, 0.2, 3, {0, 0, -1}}, // a cap of height 0.1 below z = 1
      {{0.5, 0.5, 1.6}, 0.3, 4, {1, 1, 0}}}; // wholly in bin 1
  // Slot 0: balls 0 and 2 in contact, the force on ball 0 (down and sideways: compressive);
  // slot 1: balls 1 and 3 apart (zero force).
  const std::vector<Slot> slots = {{0, 2, {0.5, -1.0, -3.0}}, {1, 3, {0, 0, 0}}};
  const auto rows = rows_of<TypeParam>(bins, balls, slots);

  // The hand computation: each sphere's share of its volume in each bin.
  const double cap = cap_volume(0.2, 0.1) / sphere_volume(0.2); // 0.15625
  EXPECT_NEAR(cap, 0.15625, 1e-15);
  const double w[4][2] = {{1, 0}, {0.5, 0.5}, {cap, 1 - cap}, {0, 1}};
  const double vbin = 0.5;
  for (int b = 0; b < 2; ++b) {
    double vol = 0, mass = 0, mom[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      vol += w[i][b] * sphere_volume(balls[i].r);
      mass += w[i][b] * balls[i].m;
      for (int d = 0; d < 3; ++d)
        mom[d] += w[i][b] * balls[i].m * balls[i].v[d];
    }
    const ProfileRow& r = rows[b];
    EXPECT_DOUBLE_EQ(r.lo, b);
    EXPECT_DOUBLE_EQ(r.hi, b + 1);
    EXPECT_NEAR(r.solid_fraction, vol / vbin, 1e-14) << "bin " << b;
    EXPECT_NEAR(r.density, mass / vbin, 1e-13) << "bin " << b;
    double u[3], kin[6] = {0, 0, 0, 0, 0, 0}, t = 0;
    for (int d = 0; d < 3; ++d) {
      u[d] = mom[d] / mass;
      EXPECT_NEAR(r.velocity[d], u[d], 1e-14) << "bin " << b << " v" << d;
    }
    for (int i = 0; i < 4; ++i) {
      double dv[3];
      for (int d = 0; d < 3; ++d)
        dv[d] = balls[i].v[d] - u[d];
      for (int q = 0; q < 6; ++q)
        kin[q] += w[i][b] * balls[i].m * dv[kA[q]] * dv[kB[q]];
      t += w[i][b] * balls[i].m * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
    }
    EXPECT_NEAR(r.temperature, t / (3 * mass), 1e-14) << "bin " << b;
    for (int q = 0; q < 6; ++q)
      EXPECT_NEAR(r.kinetic[q], kin[q] / vbin, 1e-13) << "bin " << b << " kinetic " << q;
  }
  // Bin 0 by hand: ball 0 (m 2, v (1,0,0)), half of ball 1 (0.5 kg, v (0,2,0)), 0.15625 of
  // ball 2 (0.46875 kg, v (0,0,-1)): 2.96875 kg, mean velocity (2, 1, -0.46875) / 2.96875.
  EXPECT_NEAR(rows[0].velocity[0], 2 / 2.96875, 1e-15);
  EXPECT_NEAR(rows[0].velocity[2], -0.46875 / 2.96875, 1e-15);
  EXPECT_NEAR(rows[0].solid_fraction,
              (sphere_volume(0.25) + 0.5 * sphere_volume(0.2) + cap_volume(0.2, 0.1)) / 0.5, 1e-15);

  // The contact: l = x_2 - x_0 = (0.1, 0.2, 0.6) from z 0.5 to 1.1: 5/6 of it in bin 0, 1/6 in
  // bin 1; the force on ball 2 is -(0.5, -1, -3), so sigma_zz = 3 * 0.6 * share / V > 0.
  const double l[3] = {0.1, 0.2, 0.6}, fj[3] = {-0.5, 1.0, 3.0};
  const double share[2] = {0.5 / 0.6, 0.1 / 0.6};
  for (int b = 0; b < 2; ++b)
    for (int q = 0; q < 9; ++q)
      EXPECT_NEAR(rows[b].contact[q], share[b] * fj[kA[q]] * l[kB[q]] / vbin, 1e-14)
          << "bin " << b << " contact " << q;
  EXPECT_GT(rows[0].contact[2], 0) << "compression is positive";
  EXPECT_NEAR(rows[0].contact[2], 3.0 * 0.5 / 0.5, 1e-14); // 3 N x 0.5 m of branch / 0.5 m^3
  EXPECT_NE(rows[0].contact[3], rows[0].contact[6]) << "xy and yx are kept apart";
}

std::vector<Ball> random_balls(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(0.1, 0.9), rad(0.01, 0.08), vel(-1, 1), mass(0.5, 2);
  std::vector<Ball> balls;
  for (int i = 0; i < n; ++i)
    balls.push_back(
        {{pos(rng), pos(rng), pos(rng)}, rad(rng), mass(rng), {vel(rng), vel(rng), vel(rng)}});
  return balls;
}

TYPED_TEST(Profiles, SumRulesOverTheBins) {
  std::mt19937_64 rng(34);
  const auto balls = random_balls(300, rng);
  std::vector<Slot> slots;
  std::uniform_int_distribution<int> pick(0, 299);
  std::uniform_real_distribution<double> force(-2, 2);
  for (int k = 0; k < 400; ++k) {
    const int i = pick(rng), j = pick(rng);
    slots.push_back({i < j ? i : j, i < j ? j : i, {force(rng), force(rng), force(rng)}});
  }
  double volume = 0, mass = 0, mom[3] = {0, 0, 0}, love[9] = {};
  for (const auto& b : balls) {
    volume += sphere_volume(b.r);
    mass += b.m;
    for (int d = 0; d < 3; ++d)
      mom[d] += b.m * b.v[d];
  }
  for (const auto& s : slots)
    for (int q = 0; q < 9; ++q)
      love[q] += -s.f[kA[q]] * (balls[s.j].x[kB[q]] - balls[s.i].x[kB[q]]);
  for (int axis = 0; axis < 3; ++axis)
    for (int nbins : {1, 7, 40}) { // 40: bins of 0.03 m, thinner than most spheres
      ProfileBins bins;
      bins.axis = axis;
      bins.bins = nbins;
      bins.lo = -0.1;
      bins.hi = 1.1;
      bins.cross_section = 2;
      const auto sums = sums_of<TypeParam>(bins, balls, slots);
      double v = 0, m = 0, p[3] = {0, 0, 0}, c[9] = {};
      for (const auto& s : sums) {
        v += s.solid_volume;
        m += s.mass;
        for (int d = 0; d < 3; ++d)
          p[d] += s.momentum[d];
        for (int q = 0; q < 9; ++q)
          c[q] += s.contact[q];
      }
      EXPECT_NEAR(v, volume, 1e-14 * volume) << "axis " << axis << ", " << nbins << " bins";
      EXPECT_NEAR(m, mass, 1e-13 * mass) << "axis " << axis << ", " << nbins << " bins";
      for (int d = 0; d < 3; ++d)
        EXPECT_NEAR(p[d], mom[d], 1e-12) << "axis " << axis << ", " << nbins << " bins";
      for (int q = 0; q < 9; ++q)
        EXPECT_NEAR(c[q], love[q], 1e-12) << "axis " << axis << ", " << nbins << " bins, " << q;
      // Thin bins: most spheres are cut, so a centre-only binning would fail the volume rule
      // bin by bin; check one bin against its direct sum too.
      if (nbins == 40) {
        const int b = 17;
        const double e0 = bins.edge(b), e1 = bins.edge(b + 1);
        double direct = 0;
        for (const auto& ball : balls) {
          const double c0 = ball.x[axis], r = ball.r;
          const double lo = std::max(e0, c0 - r), hi = std::min(e1, c0 + r);
          if (hi <= lo)
            continue;
          // The slice between the planes lo and hi: the cap above lo minus the cap above hi.
          direct += cap_volume(r, c0 + r - lo) - cap_volume(r, c0 + r - hi);
        }
        EXPECT_NEAR(sums[b].solid_volume, direct, 1e-15) << "axis " << axis;
      }
    }
}

// A box periodic along x and z, [0, 2) each; profiles along z in two bins.
ProfileBins periodic_bins() {
  ProfileBins b = two_bins();
  b.box.axes = 1u | 4u;
  b.box.lo[0] = b.box.lo[2] = 0;
  b.box.length[0] = b.box.length[2] = 2;
  return b;
}

void expect_same_stress(const std::vector<ProfileRow>& a, const std::vector<ProfileRow>& b,
                        const char* what) {
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int q = 0; q < 9; ++q)
      EXPECT_NEAR(a[k].contact[q], b[k].contact[q], 1e-13)
          << what << ": bin " << k << " component " << q;
}

TYPED_TEST(Profiles, APairAcrossAPeriodicFaceGivesTheStressOfThePairInside) {
  const ProfileBins bins = periodic_bins();
  const double f[3] = {0.25, -0.5, -2.0};
  auto pair = [&](double xa, double za, double xb, double zb, unsigned char image) {
    std::vector<Ball> balls = {{{xa, 1, za}, 0.2, 1, {0, 0, 0}}, {{xb, 1, zb}, 0.2, 1, {0, 0, 0}}};
    return rows_of<TypeParam>(bins, balls, {{0, 1, {f[0], f[1], f[2]}, image}});
  };
  // Inside: z 0.9 -> 1.3 across the bins' boundary (a quarter in bin 0), x 0.95 -> 1.25.
  const auto inside = pair(0.95, 0.9, 1.25, 1.3, PeriodicBox::kNoShift);
  EXPECT_NEAR(inside[0].contact[2], 0.25 * 2.0 * 0.4 / 0.5, 1e-14);
  EXPECT_NEAR(inside[1].contact[2], 0.75 * 2.0 * 0.4 / 0.5, 1e-14);
  // Across the x face: a at x 1.95, b at 0.25 seen as 2.25.
  expect_same_stress(pair(1.95, 0.9, 0.25, 1.3, PeriodicBox::code(1, 0, 0)), inside, "x face");
  // Across the z face, one bin up (the bins swap): a at z 1.9, b at 0.3 seen as 2.3.
  auto across_z = pair(0.95, 1.9, 1.25, 0.3, PeriodicBox::code(0, 0, 1));
  std::swap(across_z[0], across_z[1]);
  expect_same_stress(across_z, inside, "z face");
  // Seen from b (b the row's owner): its partner a at 1.9 - 2 = -0.1, the force on b reversed.
  {
    std::vector<Ball> balls = {{{1.25, 1, 0.3}, 0.2, 1, {0, 0, 0}},
                               {{0.95, 1, 1.9}, 0.2, 1, {0, 0, 0}}};
    auto rows = rows_of<TypeParam>(bins, balls,
                                   {{0, 1, {-f[0], -f[1], -f[2]}, PeriodicBox::code(0, 0, -1)}});
    std::swap(rows[0], rows[1]);
    expect_same_stress(rows, inside, "z face, from the other side");
  }
  // Between list builds: a 0.05 past the upper z face (at 2.05, not yet wrapped), b at 0.45 seen
  // as 2.45: binned as the pair at 0.05 -> 0.45, wholly in bin 0.
  expect_same_stress(pair(0.95, 2.05, 1.25, 0.45, PeriodicBox::code(0, 0, 1)),
                     pair(0.95, 0.05, 1.25, 0.45, PeriodicBox::kNoShift), "past the face");
}

TYPED_TEST(Profiles, ASphereCutByAPeriodicFaceCountsItsCapOnTheOtherSide) {
  const ProfileBins bins = periodic_bins();
  // At z 1.95, r 0.1: a cap of height 0.05 beyond z = 2 belongs to bin 0; the same sphere past
  // the face (2.05, between builds) and just inside the lower face (0.05) mirror it.
  for (double z : {1.95, 2.05, 0.05, -0.05}) {
    const std::vector<Ball> balls = {{{1, 1, z}, 0.1, 2, {0, 0, 3}}};
    const auto sums = sums_of<TypeParam>(bins, balls, {});
    const double cap = cap_volume(0.1, 0.05), whole = sphere_volume(0.1);
    const double wz = z < 0 ? z + 2 : (z >= 2 ? z - 2 : z); // wrapped
    const double upper = wz > 1 ? whole - cap : cap;        // what lies in bin 1
    EXPECT_NEAR(sums[1].solid_volume, upper, 1e-16) << "z " << z;
    EXPECT_NEAR(sums[0].solid_volume, whole - upper, 1e-16) << "z " << z;
    EXPECT_NEAR(sums[0].solid_volume + sums[1].solid_volume, whole, 1e-17) << "z " << z;
    EXPECT_NEAR(sums[0].momentum[2] + sums[1].momentum[2], 6.0, 1e-14) << "z " << z;
  }
}

// The profiles of a simulation's current state, as app/profiles_output.hpp computes them.
template <class Sim>
std::vector<ProfileRow> rows_of(const ProfileBins& bins, const Sim& sim) {
  const auto& p = sim.particles();
  const auto& nb = sim.neighbors();
  const auto sums =
      profile_sums(bins, p.x, p.v, p.mass, p.radius, sim.n(), nb.index.owner, nb.cur.neighbors,
                   nb.cur.image, sim.slot_results().force, nb.pairs);
  std::vector<ProfileRow> rows;
  for (int b = 0; b < bins.bins; ++b)
    rows.push_back(profile_row(bins, b, sums[b]));
  return rows;
}

TYPED_TEST(Profiles, ASimulatedPairAcrossAPeriodicFaceHasTheProfilesOfThePairInside) {
  using namespace rolldem::validation;
  constexpr double r = 1.0 / 64, lo = 0.5, length = 0.125; // the box of tests/test_periodic.cpp
  auto scene_of = [&](double za, double zb, bool periodic) {
    scene::Scene s = empty_scene({glass_material("g", 0.75, 30, 0)});
    // Touching (overlap 0.037 r), sliding past each other along x: normal and tangential force.
    s.particles = {ball(r, {0.56, 0.5625, za}, {0.01, 0, 0}, "g"),
                   ball(r, {0.57, 0.5625, zb}, {-0.01, 0, 0.001}, "g")};
    if (periodic) {
      s.simulation.periodic = {false, false, true};
      s.simulation.domain_min = scene::Vec3d{-10, -10, lo};
      s.simulation.domain_max = scene::Vec3d{10, 10, lo + length};
    }
    return s;
  };
  // Inside: z 0.55 -> 0.579 across the bins' face at 0.5625. Periodic: the same pair two bins
  // (0.0625) up, straddling the face at 0.625: b at 0.6415 - 0.125 = 0.5165.
  Simulation<TypeParam> in(simulation_config(scene_of(0.55, 0.579, false)));
  Simulation<TypeParam> per(simulation_config(scene_of(0.6125, 0.5165, true)));
  for (int step = 0; step < 3; ++step) { // the overlap pushes them apart within some 20 steps
    in.step();
    per.step();
  }
  ProfileBins bins;
  bins.axis = 2;
  bins.bins = 4;
  bins.lo = lo;
  bins.hi = lo + length;
  bins.cross_section = 0.01;
  const auto a = rows_of(bins, in);
  bins.box = per.periodic_box();
  ASSERT_TRUE(bins.periodic());
  const auto b = rows_of(bins, per);
  double scale = 0;
  for (const auto& row : a)
    for (double c : row.contact)
      scale = std::max(scale, std::abs(c));
  ASSERT_GT(a[1].contact[2], 0) << "the pair is in contact, compressed";
  ASSERT_GT(a[2].contact[2], 0) << "its branch vector crosses into bin 2";
  ASSERT_NE(a[1].contact[4], 0) << "an oblique pair";
  for (int k = 0; k < 4; ++k) {
    const ProfileRow &x = a[k], &y = b[(k + 2) % 4];
    EXPECT_NEAR(x.solid_fraction, y.solid_fraction, 1e-12) << "bin " << k;
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(x.velocity[d], y.velocity[d], 1e-12) << "bin " << k;
    for (int q = 0; q < 9; ++q)
      EXPECT_NEAR(x.contact[q], y.contact[q], 1e-9 * scale) << "bin " << k << " contact " << q;
  }
}

TYPED_TEST(Profiles, SameBitsAsSerial) {
  std::mt19937_64 rng(7);
  const auto balls = random_balls(500, rng);
  std::vector<Slot> slots;
  std::uniform_int_distribution<int> pick(0, 499);
  std::uniform_real_distribution<double> force(-2, 2);
  for (int k = 0; k < 800; ++k) {
    const int i = pick(rng), j = pick(rng);
    slots.push_back({i < j ? i : j, i < j ? j : i, {force(rng), force(rng), force(rng)}});
  }
  ProfileBins bins;
  bins.axis = 1;
  bins.bins = 13;
  bins.lo = 0;
  bins.hi = 1;
  bins.cross_section = 1;
  const auto a = sums_of<TypeParam>(bins, balls, slots);
  const auto b = sums_of<Kokkos::Serial>(bins, balls, slots);
  // CPUs: a team is one thread, each bin's sums in one order. GPUs: a team's reduction tree.
  constexpr bool host =
      Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename TypeParam::memory_space>::accessible;
  for (int k = 0; k < bins.bins; ++k) {
    if (host) {
      EXPECT_EQ(std::memcmp(&a[k], &b[k], sizeof a[k]), 0) << "bin " << k;
    } else {
      EXPECT_NEAR(a[k].solid_volume, b[k].solid_volume, 1e-14) << "bin " << k;
      for (int q = 0; q < 9; ++q)
        EXPECT_NEAR(a[k].contact[q], b[k].contact[q], 1e-12) << "bin " << k;
    }
  }
}

} // namespace
