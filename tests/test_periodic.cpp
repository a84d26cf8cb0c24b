// Periodic boundaries (kernels/periodic_box.hpp) through Simulation, on every backend:
// - a pair across each periodic face evolves with the same bits as the same pair placed
//   inside (the scalar loop and, with 10,000 bystanders, the SIMD lanes), through a wrap;
// - a periodic gas without gravity conserves momentum to round-off over 10^4 steps, while
//   particles wrap and pairs touch across the faces;
// - a particle leaving through a face re-enters with its velocity, its image counted, and its
//   unwrapped displacement (the renderer's too) continuous;
// - a checkpoint holds the image counters and the slots' images: a restored run continues bit
//   for bit.
//
// Bit-identity of the shifted pair needs exact shifts: the box is [0.5, 0.625) along the tested
// axis, so both images of the moved sphere lie in the binade [0.5, 1), where adding the length
// 0.125 (a multiple of its ulp) is exact and rounding x + dx is the same on both images.
#include "backends.hpp"
#include "kernels/simulation.hpp"
#include "render/field_kernel.hpp"
#include "setup/simulation_config.hpp"
#include "validate/scene_builders.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

namespace {

using namespace rolldem;
using namespace rolldem::validation;

template <class T>
class Periodic : public ::testing::Test {};
TYPED_TEST_SUITE(Periodic, rolldem::test::Backends, BackendNames);

template <class View>
auto host(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The same bits, or both zero (a history negated for the other orientation may be -0).
bool same_value(double a, double b) {
  return same_bits(a, b) || (a == 0 && b == 0);
}

constexpr double kLo = 0.5, kLength = 0.125, kR = 1.0 / 64;

scene::Scene rough_scene() {
  return empty_scene({glass_material("g", 0.75, 30, 20, scene::RollingModel::Cdt)});
}

void make_periodic(scene::Scene& s, const std::array<bool, 3>& axes, scene::Vec3d lo,
                   scene::Vec3d hi) {
  s.simulation.periodic = axes;
  s.simulation.domain_min = lo;
  s.simulation.domain_max = hi;
}

// The pair of the face test: sphere a just inside the upper face along `axis`, sphere b just
// past it (inside: at x; periodic: at x - L, just inside the lower face), both drifting towards
// the lower face so that b crosses it during the contact. `bystanders` spheres far away along
// another axis lift the count to the SIMD lanes' threshold.
std::vector<scene::Particle> face_pair(int axis, bool b_first, int bystanders, bool shifted) {
  const int e = (axis + 1) % 3, f = (axis + 2) % 3;
  const double eps = 1.0 / 512, gap = 2 * kR - 1.0 / 4096; // b is eps past the face
  scene::Vec3d xa{}, xb{}, va{}, vb{}, wa{}, wb{};
  xa[axis] = kLo + kLength - (gap - eps);
  xb[axis] = kLo + kLength + eps - (shifted ? kLength : 0);
  xa[e] = xb[e] = 0.5625;
  xb[e] += 1.0 / 256; // oblique
  xa[f] = xb[f] = 0.5625;
  va[axis] = -5.0;
  vb[axis] = -5.0 - 0.01; // approaching at 1 cm/s
  va[e] = 0.02, vb[f] = -0.03;
  wa = {1, -2, 3}, wb = {-0.5, 0.25, 4};
  std::vector<scene::Particle> ps = {ball(kR, xa, va, "g"), ball(kR, xb, vb, "g")};
  ps[0].angular_velocity = wa, ps[1].angular_velocity = wb;
  if (b_first)
    std::swap(ps[0], ps[1]);
  const int side = static_cast<int>(std::ceil(std::sqrt(bystanders)));
  for (int k = 0; k < bystanders; ++k) { // a sparse sheet, 1 m away along e, at rest
    scene::Vec3d x{};
    x[axis] = kLo + kLength / 2;
    x[e] = 2.0 + 0.05 * (k % side);
    x[f] = 0.05 * (k / side);
    ps.push_back(ball(kR, x, {0, 0, 0}, "g"));
  }
  return ps;
}

// The half-list slot of the pair of ids (a, b), or -1.
template <class Sim>
int slot_of(const Sim& sim, int id_a, int id_b) {
  const auto at = sim.index_of_ids();
  const int i = std::min(at[id_a], at[id_b]), j = std::max(at[id_a], at[id_b]);
  const auto& nb = sim.neighbors().cur;
  const auto off = host(nb.offset), cnt = host(nb.count), idx = host(nb.neighbors);
  for (int k = off(i); k < off(i) + cnt(i); ++k)
    if (idx(k) == j)
      return k;
  return -1;
}

} // namespace

TYPED_TEST(Periodic, PairAcrossEachFaceHasTheBitsOfThePairInside) {
  for (int bystanders : {0, 10000}) // the scalar loop, then the SIMD lanes
    for (int axis = 0; axis < 3; ++axis)
      for (bool b_first : {false, true}) {
        SCOPED_TRACE("axis " + std::to_string(axis) + (b_first ? ", b first" : ", a first") + ", " +
                     std::to_string(bystanders) + " bystanders");
        scene::Scene in = rough_scene(), per = rough_scene();
        in.particles = face_pair(axis, b_first, bystanders, false);
        per.particles = face_pair(axis, b_first, bystanders, true);
        std::array<bool, 3> axes{false, false, false};
        axes[axis] = true;
        scene::Vec3d lo{-10, -10, -10}, hi{10, 10, 10};
        lo[axis] = kLo, hi[axis] = kLo + kLength;
        make_periodic(per, axes, lo, hi);
        Simulation<TypeParam> a(simulation_config(in)), b(simulation_config(per));
        ASSERT_EQ(a.dt(), b.dt());
        const int id_a = b_first ? 1 : 0, id_b = b_first ? 0 : 1;
        bool touched = false, crossed_image = false;
        for (int step = 0; step < 120; ++step) {
          a.step();
          b.step();
          const auto ia = a.index_of_ids(), ib = b.index_of_ids();
          const auto& pa = a.particles();
          const auto& pb = b.particles();
          const auto xa = host(pa.x), xb = host(pb.x), img = host(pb.image);
          const auto va = host(pa.v), vb = host(pb.v), wa = host(pa.omega), wb = host(pb.omega);
          const auto fa = host(pa.force), fb = host(pb.force);
          const auto ta = host(pa.torque), tb = host(pb.torque);
          for (int id : {id_a, id_b}) {
            const int p = ia[id], q = ib[id];
            for (int d = 0; d < 3; ++d) {
              // The periodic copy of b starts one length below; a wrap adds it back.
              const double offset = id == id_b && d == axis ? kLength : 0;
              const double unwrapped = xb(q, d) + (img(q, d) + (offset > 0 ? 1 : 0)) * kLength;
              ASSERT_TRUE(same_bits(xa(p, d), d == axis ? unwrapped : xb(q, d)))
                  << "step " << step << " id " << id << " x" << d << ": " << xa(p, d) << " vs "
                  << unwrapped;
              ASSERT_TRUE(same_bits(va(p, d), vb(q, d))) << "step " << step << " v" << d;
              ASSERT_TRUE(same_bits(wa(p, d), wb(q, d))) << "step " << step << " w" << d;
              ASSERT_TRUE(same_bits(fa(p, d), fb(q, d))) << "step " << step << " F" << d;
              ASSERT_TRUE(same_bits(ta(p, d), tb(q, d))) << "step " << step << " T" << d;
            }
          }
          const int sa = slot_of(a, id_a, id_b), sb = slot_of(b, id_a, id_b);
          ASSERT_GE(sa, 0);
          ASSERT_GE(sb, 0);
          // Same orientation in both lists (the same ids are the lower index): same histories.
          const bool same_owner = (ia[id_a] < ia[id_b]) == (ib[id_a] < ib[id_b]);
          const auto sha = host(a.neighbors().cur.shear), shb = host(b.neighbors().cur.shear);
          const auto spa = host(a.neighbors().cur.spring), spb = host(b.neighbors().cur.spring);
          for (int d = 0; d < 3; ++d) {
            const double sign = same_owner ? 1 : -1;
            ASSERT_TRUE(same_value(sha(sa, d), sign * shb(sb, d))) << "step " << step;
            ASSERT_TRUE(same_value(spa(sa, d), sign * spb(sb, d))) << "step " << step;
          }
          touched |=
              fa(ia[id_a], axis) != 0 &&
              sha(sa, 0) * sha(sa, 0) + sha(sa, 1) * sha(sa, 1) + sha(sa, 2) * sha(sa, 2) > 0;
          const auto code = host(b.neighbors().cur.image)(sb);
          crossed_image |= code != PeriodicBox::kNoShift;
        }
        EXPECT_TRUE(touched) << "the pair never touched with a tangential spring";
        EXPECT_TRUE(crossed_image) << "the pair's slot never held an image";
        EXPECT_EQ(host(b.particles().image)(b.index_of_ids()[id_b], axis), -1)
            << "b should have wrapped across the lower face";
        EXPECT_GE(b.neighbors().builds, 2);
      }
}

TYPED_TEST(Periodic, GasConservesMomentumAcrossTheFaces) {
  scene::Scene s = rough_scene();
  const double side = 0.02, d = 2e-3;
  s.particles = cloud(400, 0.8 * d, d, {0, 0, 0}, {side, side, side}, "g", 7);
  randomise_velocities(s.particles, 1.0, 11);
  make_periodic(s, {true, true, true}, {0, 0, 0}, {side, side, side});
  Simulation<TypeParam> sim(simulation_config(s));
  auto momentum = [&](double& scale) {
    const auto v = host(sim.particles().v), m = host(sim.particles().mass);
    Vec3 p{0, 0, 0};
    scale = 0;
    for (int i = 0; i < sim.n(); ++i) {
      p = p + m(i) * load3(v, i);
      scale += m(i) * norm(load3(v, i));
    }
    return p;
  };
  double scale0 = 0;
  const Vec3 p0 = momentum(scale0);
  long cross_contacts = 0;
  for (int step = 0; step < 10000; ++step) {
    sim.step();
    if (step % 100 == 0) { // touching slots with an image: contacts across a face
      const auto& nb = sim.neighbors().cur;
      const auto x = host(sim.particles().x), r = host(sim.particles().radius);
      const auto off = host(nb.offset), cnt = host(nb.count), idx = host(nb.neighbors);
      const auto img = host(nb.image);
      const PeriodicBox box = sim.periodic_box();
      for (int i = 0; i < sim.n(); ++i)
        for (int k = off(i); k < off(i) + cnt(i); ++k) {
          if (img(k) == PeriodicBox::kNoShift)
            continue;
          const int j = idx(k);
          const Vec3 dx = load3(x, j) + box.shift<double>(img(k)) - load3(x, i);
          cross_contacts += norm(dx) < r(i) + r(j);
        }
    }
  }
  double scale = 0;
  const Vec3 p = momentum(scale);
  const Vec3 dp = p - p0;
  printf("[ measured ] periodic gas, 10^4 steps: |dP| / sum m|v| = %.2e (start %.2e), %ld "
         "contacts across faces sampled\n",
         norm(dp) / scale0, norm(p0) / scale0, cross_contacts);
  EXPECT_LE(norm(dp), 1e-12 * scale0);
  EXPECT_GT(cross_contacts, 0);
  int wraps = 0;
  const auto img = host(sim.particles().image);
  for (int i = 0; i < sim.n(); ++i)
    for (int c = 0; c < 3; ++c)
      wraps += std::abs(img(i, c));
  EXPECT_GT(wraps, 50) << "particles should cross the faces many times";
  EXPECT_GT(scale, 0.05 * scale0) << "the gas should still be moving";
  // Nobody lost: every centre inside the box, but for the half skin of drift since a build.
  const auto x = host(sim.particles().x);
  for (int i = 0; i < sim.n(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(x(i, c), -d) << i;
      EXPECT_LE(x(i, c), side + d) << i;
    }
}

TYPED_TEST(Periodic, LeavingParticleReentersWithItsVelocity) {
  scene::Scene s = rough_scene();
  const double v0 = 3.0;
  s.particles = {ball(1e-3, {0.0095, 0.005, 0.005}, {v0, 0.25, 0}, "g")};
  make_periodic(s, {true, false, false}, {0, 0, 0}, {0.01, 0.01, 0.01});
  Simulation<TypeParam> sim(simulation_config(s));
  const double dt = sim.dt();
  double prev = 0.0095;
  int wrapped_at = -1;
  for (int step = 1; step <= 4000; ++step) {
    sim.step();
    const auto x = host(sim.particles().x), v = host(sim.particles().v);
    const auto img = host(sim.particles().image);
    ASSERT_EQ(v(0, 0), v0); // no force: the velocity is kept exactly
    const double unwrapped = x(0, 0) + img(0, 0) * 0.01;
    ASSERT_NEAR(unwrapped - prev, v0 * dt, 1e-12) << "step " << step; // continuous
    ASSERT_NEAR(unwrapped, 0.0095 + v0 * dt * step, 1e-10);
    prev = unwrapped;
    if (img(0, 0) > 0 && wrapped_at < 0)
      wrapped_at = step;
    if (sim.neighbors().builds > 1) { // wrapped at a list build, inside the box up to skin/2
      ASSERT_LE(x(0, 0), 0.01 + sim.neighbors().skin);
    }
  }
  const auto img = host(sim.particles().image);
  const auto x = host(sim.particles().x);
  EXPECT_GT(wrapped_at, 0);
  EXPECT_GE(img(0, 0), 4 * v0 * dt * 4000 / 0.04 - 1); // several laps (about 0.04 m / lap... )
  EXPECT_EQ(img(0, 1), 0);
  EXPECT_GE(x(0, 0), -sim.neighbors().skin);
  // The renderer's displacement is the unwrapped one.
  using Dev = typename Simulation<TypeParam>::device_type;
  render::FieldView<Dev> ux("ux", 1);
  render::compute_field(sim.particles(), render::Field::Ux, 1, ux, sim.periodic_box());
  const double expect = v0 * sim.time();
  EXPECT_NEAR(host(ux)(0), expect, 1e-6 * expect); // float values
  // Resetting the reference keeps it unwrapped: zero displacement now.
  sim.reset_reference();
  render::compute_field(sim.particles(), render::Field::Ux, 1, ux, sim.periodic_box());
  EXPECT_EQ(host(ux)(0), 0.0f);
}

TYPED_TEST(Periodic, CheckpointKeepsImagesAndContinuesBitForBit) {
  scene::Scene s = rough_scene();
  const double side = 0.016, d = 2e-3;
  s.particles = cloud(200, 0.8 * d, d, {0, 0, 0}, {side, side, side}, "g", 3);
  randomise_velocities(s.particles, 1.0, 5);
  make_periodic(s, {true, true, false}, {0, 0, 0}, {side, side, side});
  s.walls = {plane_wall("floor", {0, 0, 0}, {0, 0, 1}, "g"),
             plane_wall("lid", {0, 0, side}, {0, 0, -1}, "g")};
  const SimulationConfig config = simulation_config(s);
  Simulation<TypeParam> a(config);
  for (int k = 0; k < 1500; ++k)
    a.step();
  std::stringstream ckpt;
  a.write_checkpoint(ckpt);
  Simulation<TypeParam> b(config);
  b.read_checkpoint(ckpt);
  for (int k = 0; k < 1500; ++k) {
    a.step();
    b.step();
  }
  const auto xa = host(a.particles().x), xb = host(b.particles().x);
  const auto ia = host(a.particles().image), ib = host(b.particles().image);
  int wraps = 0;
  for (int i = 0; i < a.n(); ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(same_bits(xa(i, c), xb(i, c))) << i;
      ASSERT_EQ(ia(i, c), ib(i, c)) << i;
      wraps += std::abs(ia(i, c));
    }
  EXPECT_GT(wraps, 0);
}
