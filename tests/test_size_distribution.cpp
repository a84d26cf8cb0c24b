// [generate] size distributions (host only, about a second): the form without components draws
// the recorded cloud bit for bit; each distribution's sample (uniform, normal, lognormal, table;
// by number and by mass) has the mean and sd of the requested truncated distribution, computed
// here independently by quadrature in d (and in closed form for the lognormal), within a few
// standard errors of the sample; mixtures by number and by mass get their counts and fractions
// and are mixed through the region; clouds repeat by seed, lie inside the region and do not
// overlap; each refusal names its key, line and column; the example scene parses.
#include "scene/generate_particles.hpp"
#include "scene/scene.hpp"
#include "scene/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace rolldem::scene;

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kHead = R"([simulation]
duration = 1.0
[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 3.0e9
poisson_ratio = 0.25
restitution = 0.75
friction_angle_deg = 30.0
[[materials]]
name = "steel"
density = 7800.0
youngs_modulus = 3.0e9
poisson_ratio = 0.3
restitution = 0.75
friction_angle_deg = 20.0
)";

// A scene of the two materials and this [generate] text.
Scene parse_generate(const std::string& generate) {
  return parse_scene_string(kHead + generate, "g.toml");
}

std::string error_of(const std::string& generate) {
  try {
    parse_generate(generate);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// --- the requested distributions, computed here in d ------------------------------------------

// An unnormalized density in d of the requested distribution (of the component's basis).
std::function<double(double)> density_of(const SizeComponent& c) {
  switch (c.distribution) {
  case SizeDistribution::Normal:
    return [m = c.mean, s = c.sd](double d) { return std::exp(-0.5 * std::pow((d - m) / s, 2)); };
  case SizeDistribution::Lognormal: {
    const double s2 = std::log(1 + c.sd * c.sd / (c.mean * c.mean));
    const double mu = std::log(c.mean) - s2 / 2;
    return [mu, s2](double d) { return std::exp(-0.5 * std::pow(std::log(d) - mu, 2) / s2) / d; };
  }
  default:
    return [](double) { return 1.0; };
  }
}

// The integral of f over [a, b]: composite Simpson, 200,000 intervals.
double integrate(const std::function<double(double)>& f, double a, double b) {
  const int n = 200000;
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i)
    s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

// Mean, sd and fourth central moment of a distribution.
struct Theory {
  double mean, sd, m4;
};

// Of d over spheres (`by_mass_weight` false) or over mass, for a component: the number
// density is the requested density by number, or the requested one / d^3 by mass.
Theory theory(const SizeComponent& c, bool mass_weighted) {
  const bool by_mass = c.basis == SizeBasis::Mass;
  // The density of spheres in d, times d^3 when weighted by mass.
  std::function<double(double)> w;
  if (c.distribution == SizeDistribution::Table) {
    double z = 0, m1 = 0;
    std::vector<std::pair<double, double>> pts;
    for (const auto& [d, f] : c.table) {
      const double n = by_mass ? f / (d * d * d) : f;
      const double weight = mass_weighted ? n * d * d * d : n;
      pts.emplace_back(d, weight);
      z += weight;
      m1 += weight * d;
    }
    const double mean = m1 / z;
    double m2 = 0, m4 = 0;
    for (const auto& [d, weight] : pts) {
      m2 += weight * std::pow(d - mean, 2) / z;
      m4 += weight * std::pow(d - mean, 4) / z;
    }
    return {mean, std::sqrt(m2), m4};
  }
  const auto f = density_of(c);
  const int power = (by_mass ? -3 : 0) + (mass_weighted ? 3 : 0);
  w = [f, power](double d) { return f(d) * std::pow(d, power); };
  const double a = c.diameter_min, b = c.diameter_max;
  const double z = integrate(w, a, b);
  const double mean = integrate([&](double d) { return w(d) * d; }, a, b) / z;
  const double m2 = integrate([&](double d) { return w(d) * std::pow(d - mean, 2); }, a, b) / z;
  const double m4 = integrate([&](double d) { return w(d) * std::pow(d - mean, 4); }, a, b) / z;
  return {mean, std::sqrt(m2), m4};
}

// --- the sample ---------------------------------------------------------------------------

// Mean and sd of d with weights (1, or d^3), and their standard errors: for weights 1 from the
// theory's moments; weighted, by the delta method from the sample (a ratio estimator).
struct SampleStats {
  double mean = 0, sd = 0, se_mean = 0, se_sd = 0;
  std::size_t n = 0;
};

SampleStats sample_stats(const std::vector<double>& d, bool mass_weighted, const Theory& t) {
  SampleStats s;
  s.n = d.size();
  double w = 0, w1 = 0;
  for (double x : d) {
    const double weight = mass_weighted ? x * x * x : 1;
    w += weight;
    w1 += weight * x;
  }
  s.mean = w1 / w;
  double var = 0;
  for (double x : d)
    var += (mass_weighted ? x * x * x : 1) * std::pow(x - s.mean, 2);
  var /= w;
  s.sd = std::sqrt(var);
  if (!mass_weighted) {
    s.se_mean = t.sd / std::sqrt(static_cast<double>(s.n));
    s.se_sd = std::sqrt((t.m4 - std::pow(t.sd, 4)) / s.n) / (2 * t.sd);
    return s;
  }
  double a = 0, b = 0;
  for (double x : d) {
    const double weight = x * x * x;
    a += weight * weight * std::pow(x - s.mean, 2);
    b += weight * weight * std::pow(std::pow(x - s.mean, 2) - var, 2);
  }
  s.se_mean = std::sqrt(a) / w;
  s.se_sd = std::sqrt(b) / w / (2 * s.sd);
  return s;
}

// The diameters of component `c` in the cloud.
std::vector<double> diameters(const GeneratedCloud& cloud, int c) {
  std::vector<double> out;
  for (std::size_t i = 0; i < cloud.particles.size(); ++i)
    if (cloud.component[i] == c)
      out.push_back(2 * cloud.particles[i].radius);
  return out;
}

const char* kRegion = "region_min = [0.0, 0.0, 0.0]\nregion_max = [0.09, 0.09, 0.09]\n";

// One component's keys in a [generate] of 20,000 spheres (29^3 = 24,389 cells of 3.06 mm).
std::string single(const std::string& keys, int count = 20000) {
  return "[generate]\nmaterial = \"glass\"\ncount = " + std::to_string(count) + "\nseed = 11\n" +
         keys + kRegion;
}

// The sample of a one-component scene against the requested distribution, in its basis and
// (by mass) by number too. Returns the sample's number mean.
double expect_moments(const std::string& keys) {
  SCOPED_TRACE(keys);
  const Scene s = parse_generate(single(keys));
  const GeneratedCloud cloud = generate_cloud(s.generate);
  const SizeComponent& c = s.generate.components.at(0);
  const std::vector<double> d = diameters(cloud, 0);
  EXPECT_EQ(d.size(), 20000u);
  for (double x : d) {
    EXPECT_GE(x, c.diameter_min);
    EXPECT_LE(x, c.diameter_max);
  }
  const bool by_mass = c.basis == SizeBasis::Mass;
  // The basis's moments, which the component asks for.
  const Theory t = theory(c, by_mass);
  const SampleStats st = sample_stats(d, by_mass, t);
  EXPECT_NEAR(st.mean, t.mean, 4 * st.se_mean) << "mean in the basis";
  EXPECT_NEAR(st.sd, t.sd, 4 * st.se_sd) << "sd in the basis";
  // The spheres' number distribution (by mass: density / d^3).
  const Theory tn = theory(c, false);
  const SampleStats sn = sample_stats(d, false, tn);
  EXPECT_NEAR(sn.mean, tn.mean, 4 * sn.se_mean) << "number mean";
  EXPECT_NEAR(sn.sd, tn.sd, 4 * sn.se_sd) << "number sd";
  // The code's own requested moments (its quadrature) and the report agree with this theory.
  const ComponentMoments m = component_moments(c);
  EXPECT_NEAR(m.number_mean, tn.mean, 1e-7 * tn.mean);
  EXPECT_NEAR(m.number_sd, tn.sd, 1e-6 * tn.sd);
  const Theory tm = theory(c, true);
  EXPECT_NEAR(m.mass_mean, tm.mean, 1e-7 * tm.mean);
  EXPECT_NEAR(m.mass_sd, tm.sd, 1e-6 * tm.sd);
  const SizeReport r = size_report(s.generate, cloud);
  EXPECT_NEAR(r.components.at(0).requested_mean, t.mean, 1e-7 * t.mean);
  EXPECT_NEAR(r.components.at(0).requested_sd, t.sd, 1e-6 * t.sd);
  EXPECT_DOUBLE_EQ(r.components.at(0).generated_mean, st.mean);
  EXPECT_NEAR(r.components.at(0).generated_sd, st.sd, 1e-12);
  return sn.mean;
}

} // namespace

// --- the form without components: the same stream, the same cloud --------------------------

namespace {

struct Pinned {
  int k;
  double r, x, y, z;
};

// Recorded from generate_particles before size distributions existed (commit 7a43123).
void expect_pinned(const std::vector<Particle>& ps, const std::vector<Pinned>& pins) {
  for (const Pinned& p : pins) {
    SCOPED_TRACE(p.k);
    ASSERT_LT(static_cast<std::size_t>(p.k), ps.size());
    EXPECT_EQ(ps[p.k].radius, p.r);
    EXPECT_EQ(ps[p.k].position[0], p.x);
    EXPECT_EQ(ps[p.k].position[1], p.y);
    EXPECT_EQ(ps[p.k].position[2], p.z);
  }
}

std::uint64_t fnv1a(const std::vector<Particle>& ps) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](double v) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ull;
    }
  };
  for (const Particle& p : ps) {
    add(p.radius);
    for (double x : p.position)
      add(x);
  }
  return h;
}

Generate old_form(unsigned long long seed, int count, double dmin, double dmax, Vec3d lo,
                  Vec3d hi) {
  Generate g;
  g.enabled = true;
  g.material = "glass";
  g.count = count;
  g.seed = seed;
  g.diameter_min = dmin;
  g.diameter_max = dmax;
  g.region_min = lo;
  g.region_max = hi;
  return g;
}

} // namespace

TEST(SizeDistribution, FormWithoutComponentsDrawsTheRecordedCloud) {
  // tests/scenes/stages.toml's cloud (and the retaining wall's: the same keys but the count).
  const Scene s = parse_generate("[generate]\nmaterial = \"glass\"\ncount = 300\nseed = 2016\n"
                                 "diameter = [0.0015, 0.0025]\nregion_min = [0.0, 0.0, 0.0]\n"
                                 "region_max = [0.2, 0.01, 0.3]\n");
  ASSERT_EQ(s.generate.components.size(), 1u);
  EXPECT_EQ(s.generate.components[0].distribution, SizeDistribution::Uniform);
  EXPECT_EQ(s.generate.components[0].basis, SizeBasis::Number);
  EXPECT_EQ(s.generate.material, "glass");
  EXPECT_EQ(s.generate.components[0].name, "glass"); // the report's name for it
  const std::vector<Particle> parsed(s.particles.begin(), s.particles.end());
  const std::vector<Pinned> stages = {{0, 0x1.167aadd19630fp-10, 0x1.66b5b95d11a93p-10,
                                       0x1.6c230b1fd3f99p-10, 0x1.63017bfa74b7ap-10},
                                      {1, 0x1.12721e9bb8dfcp-10, 0x1.e17f2afacf236p-9,
                                       0x1.7bf3ae170e0b2p-10, 0x1.72c622abcd6aep-10},
                                      {2, 0x1.1a1826537ef84p-10, 0x1.a9e3e4ec4f872p-8,
                                       0x1.203f0d04dbb76p-10, 0x1.4767bc0d25b38p-10},
                                      {150, 0x1.2d98eb903f5e6p-10, 0x1.7a9271efdc84p-3,
                                       0x1.edaa4a2e2c0a8p-9, 0x1.3c0ce3fde69a1p-10},
                                      {299, 0x1.026cd4c98a73ap-10, 0x1.567b43f8966d6p-3,
                                       0x1.55dd6fbde5617p-10, 0x1.dcdab0c2bb3c2p-9}};
  expect_pinned(parsed, stages);
  EXPECT_EQ(fnv1a(parsed), 0x6ca1972ec97b5e0dull); // every sphere, every bit
  // The struct as code outside the parser fills it (no components) draws the same cloud.
  const Generate g = old_form(2016, 300, 0.0015, 0.0025, {0, 0, 0}, {0.2, 0.01, 0.3});
  EXPECT_EQ(fnv1a(generate_particles(g)), 0x6ca1972ec97b5e0dull);

  expect_pinned(generate_particles(old_form(7, 50, 0.001, 0.003, {-0.05, 0, 0}, {0.15, 0.02, 0.3})),
                {{0, 0x1.48d45f6e8275ap-10, -0x1.8b098f581b5b7p-5, 0x1.59cbce685549ap-10,
                  0x1.c9b65cc6a18fep-10},
                 {1, 0x1.503603226fef5p-11, -0x1.7a7a1b17e33e3p-5, 0x1.160278070aa88p-9,
                  0x1.25e546f69dd96p-9},
                 {25, 0x1.1e7a5854658d9p-11, 0x1.bb617bcf0458cp-6, 0x1.1ef043c05efbcp-9,
                  0x1.c4277eb8fbbbcp-10},
                 {49, 0x1.ebba5b9ecc91fp-11, 0x1.a1a46897b01f3p-4, 0x1.eb4874142dca8p-10,
                  0x1.f1d350af081ccp-11}});
  expect_pinned(generate_particles(old_form(1, 10, 0.002, 0.002, {0, 0, 0}, {0.02, 0.02, 0.2})),
                {{0, 0x1.0624dd2f1a9fcp-10, 0x1.07930762b81e8p-10, 0x1.0ae015b472ce9p-10,
                  0x1.065d4cec7b41ep-10},
                 {9, 0x1.0624dd2f1a9fcp-10, 0x1.0a07b34f68006p-10, 0x1.8ea910685e24cp-9,
                  0x1.091d3f53e95d8p-10}});
  // One component written as [[generate.components]] is the same draw too.
  const Scene one = parse_generate(
      "[generate]\ncount = 300\nseed = 2016\nregion_min = [0.0, 0.0, 0.0]\n"
      "region_max = [0.2, 0.01, 0.3]\n[[generate.components]]\nmaterial = \"glass\"\n"
      "diameter = [0.0015, 0.0025]\n");
  EXPECT_EQ(fnv1a(one.particles), 0x6ca1972ec97b5e0dull);
}

// --- each distribution's moments --------------------------------------------------------------

TEST(SizeDistribution, UniformByNumberAndByMass) {
  expect_moments("diameter = [0.001, 0.003]\n");
  expect_moments("diameter = [0.001, 0.003]\nbasis = \"mass\"\n");
}

TEST(SizeDistribution, TruncatedNormalByNumberAndByMass) {
  expect_moments("distribution = \"normal\"\nmean = 0.002\nsd = 0.0004\ndiameter = [0.0012, "
                 "0.003]\n");
  expect_moments("distribution = \"normal\"\nmean = 0.0018\nsd = 0.0006\ndiameter = [0.001, "
                 "0.003]\nbasis = \"mass\"\n");
}

TEST(SizeDistribution, TruncatedLognormalByNumberAndByMassDiffer) {
  const std::string keys = "distribution = \"lognormal\"\nmean = 0.0015\nsd = 0.0005\n"
                           "diameter = [0.0006, 0.003]\n";
  const double by_number = expect_moments(keys);
  const double by_mass = expect_moments(keys + "basis = \"mass\"\n");
  // The same curve by mass has more small spheres by number: its number mean lies well below
  // (untruncated, Hatch-Choate: exp(mu - 3 sigma^2 + sigma^2/2) against exp(mu + sigma^2/2), a
  // factor exp(-3 sigma^2) = 0.74 here), many standard errors apart.
  const double s2 = std::log(1 + 0.0005 * 0.0005 / (0.0015 * 0.0015));
  EXPECT_LT(by_mass, by_number * std::exp(-3 * s2) * 1.15);
  EXPECT_GT(by_number - by_mass, 50 * 0.0005 / std::sqrt(20000.0));

  // The lognormal's truncated moments in closed form agree with this test's quadrature:
  // E[d^k; a < d < b] = exp(k mu + k^2 s^2 / 2) (Phi((ln b - mu - k s^2)/s) - Phi(...a...)).
  const double mu = std::log(0.0015) - s2 / 2, s = std::sqrt(s2);
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  auto partial = [&](int k) {
    return std::exp(k * mu + k * k * s2 / 2) *
           (phi((std::log(0.003) - mu - k * s2) / s) - phi((std::log(0.0006) - mu - k * s2) / s));
  };
  const Scene sc = parse_generate(single(keys));
  const Theory t = theory(sc.generate.components[0], false);
  EXPECT_NEAR(t.mean, partial(1) / partial(0), 1e-9 * t.mean);
  EXPECT_NEAR(t.sd, std::sqrt(partial(2) / partial(0) - std::pow(partial(1) / partial(0), 2)),
              1e-7 * t.sd);
}

TEST(SizeDistribution, TableByNumberAndByMass) {
  const std::string table =
      "distribution = \"table\"\ntable = [[0.003, 0.3], [0.001, 0.2], [0.002, 0.5]]\n";
  expect_moments(table);
  expect_moments(table + "basis = \"mass\"\n");
  // Each diameter's share of the spheres: the table's, or by mass fraction / d^3.
  for (const bool by_mass : {false, true}) {
    const Scene s = parse_generate(single(table + (by_mass ? "basis = \"mass\"\n" : "")));
    const GeneratedCloud cloud = generate_cloud(s.generate);
    std::map<double, int> seen;
    for (const Particle& p : cloud.particles)
      ++seen[2 * p.radius];
    ASSERT_EQ(seen.size(), 3u);
    const double w[3] = {0.2, 0.5, 0.3}, d[3] = {0.001, 0.002, 0.003};
    double z = 0;
    for (int i = 0; i < 3; ++i)
      z += by_mass ? w[i] / std::pow(d[i], 3) : w[i];
    for (int i = 0; i < 3; ++i) {
      const double p = (by_mass ? w[i] / std::pow(d[i], 3) : w[i]) / z;
      const double se = std::sqrt(p * (1 - p) / 20000);
      EXPECT_NEAR(seen[d[i]] / 20000.0, p, 4 * se) << by_mass << " " << d[i];
    }
  }
}

// --- mixtures ---------------------------------------------------------------------------------

namespace {

const char* kNumberMix = R"([generate]
count = 10001
seed = 5
region_min = [0.0, 0.0, 0.0]
region_max = [0.07, 0.07, 0.07]
[[generate.components]]
name = "coarse"
material = "glass"
fraction = 0.3
diameter = [0.0015, 0.0025]
[[generate.components]]
material = "steel"
fraction = 0.7
distribution = "normal"
mean = 0.002
sd = 0.0002
diameter = [0.0015, 0.0025]
)";

const char* kMassMix = R"([generate]
count = 8000
seed = 9
fractions = "mass"
region_min = [0.0, 0.0, 0.0]
region_max = [0.07, 0.07, 0.07]
[[generate.components]]
material = "glass"
fraction = 0.5
distribution = "lognormal"
mean = 0.0015
sd = 0.0004
diameter = [0.0008, 0.003]
[[generate.components]]
material = "steel"
fraction = 0.5
distribution = "table"
table = [[0.002, 0.5], [0.0025, 0.5]]
basis = "mass"
)";

} // namespace

TEST(SizeDistribution, MixtureByNumberHitsItsCountsAndIsMixed) {
  const Scene s = parse_generate(kNumberMix);
  const Generate& g = s.generate;
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_EQ(g.components[0].name, "coarse");
  EXPECT_EQ(g.components[1].name, "steel"); // named after its material
  // 3000.3 and 7000.7: the larger remainder gets the last sphere.
  EXPECT_EQ(component_counts(g), (std::vector<long>{3000, 7001}));
  const GeneratedCloud cloud = generate_cloud(g);
  ASSERT_EQ(s.particles.size(), 10001u);
  long glass = 0;
  for (std::size_t i = 0; i < cloud.particles.size(); ++i) {
    EXPECT_EQ(cloud.particles[i].material, cloud.component[i] == 0 ? "glass" : "steel");
    EXPECT_EQ(s.particles[i].material, cloud.particles[i].material);
    glass += cloud.component[i] == 0;
  }
  EXPECT_EQ(glass, 3000);
  // Mixed, not layered: the share of the first component in each fifth of the cells (bottom
  // to top) is 0.3 within a few binomial standard errors.
  const std::size_t n = cloud.particles.size(), part = n / 5;
  for (int q = 0; q < 5; ++q) {
    long in = 0;
    for (std::size_t i = q * part; i < (q + 1) * part; ++i)
      in += cloud.component[i] == 0;
    const double share = static_cast<double>(in) / part;
    EXPECT_NEAR(share, 0.3, 4 * std::sqrt(0.3 * 0.7 / part)) << "fifth " << q;
  }
  // Each component has its own distribution.
  for (int c = 0; c < 2; ++c) {
    const std::vector<double> d = diameters(cloud, c);
    const Theory t = theory(g.components[c], false);
    const SampleStats st = sample_stats(d, false, t);
    EXPECT_NEAR(st.mean, t.mean, 4 * st.se_mean) << c;
    EXPECT_NEAR(st.sd, t.sd, 4 * st.se_sd) << c;
  }
  const SizeReport r = size_report(g, cloud);
  EXPECT_EQ(r.count, 10001);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[0].count, 3000);
  EXPECT_DOUBLE_EQ(r.components[0].requested_number_fraction, 0.3);
  EXPECT_DOUBLE_EQ(r.components[0].generated_number_fraction, 3000.0 / 10001);
  EXPECT_NEAR(r.components[0].generated_mass_fraction + r.components[1].generated_mass_fraction, 1,
              1e-12);
  EXPECT_LT(r.d10, r.d50);
  EXPECT_LT(r.d50, r.d90);
}

TEST(SizeDistribution, MixtureByMassHitsItsMassFractions) {
  const Scene s = parse_generate(kMassMix);
  const Generate& g = s.generate;
  // The counts from each component's mean sphere mass, computed here.
  double mass[2];
  for (int c = 0; c < 2; ++c) {
    const SizeComponent& comp = g.components[c];
    double mean_d3 = 0;
    if (comp.distribution == SizeDistribution::Table) {
      double z = 0;
      for (const auto& [d, f] : comp.table) {
        mean_d3 += f; // by mass: number ~ f / d^3, so E[d^3] = sum f / sum f / d^3
        z += f / (d * d * d);
      }
      mean_d3 /= z;
    } else {
      const auto f = density_of(comp);
      mean_d3 = integrate([&](double d) { return f(d) * d * d * d; }, comp.diameter_min,
                          comp.diameter_max) /
                integrate(f, comp.diameter_min, comp.diameter_max);
    }
    mass[c] = comp.density * kPi / 6 * mean_d3;
  }
  const double share0 = (0.5 / mass[0]) / (0.5 / mass[0] + 0.5 / mass[1]);
  const std::vector<long> counts = component_counts(g);
  EXPECT_NEAR(counts[0], 8000 * share0, 1.0);
  EXPECT_EQ(counts[0] + counts[1], 8000);
  EXPECT_GT(counts[0], 3 * counts[1]); // glass is lighter and smaller: many more spheres

  const GeneratedCloud cloud = generate_cloud(g);
  // The sample's mass fraction of glass: 0.5 within a few standard errors of a sum of the
  // fixed counts' random sphere masses (its variance from the sample).
  double m[2] = {0, 0}, m2[2] = {0, 0};
  long n[2] = {0, 0};
  for (std::size_t i = 0; i < cloud.particles.size(); ++i) {
    const int c = cloud.component[i];
    const double mi =
        g.components[c].density * 4.0 / 3 * kPi * std::pow(cloud.particles[i].radius, 3);
    m[c] += mi;
    m2[c] += mi * mi;
    ++n[c];
  }
  const double total = m[0] + m[1], f0 = m[0] / total;
  double var[2];
  for (int c = 0; c < 2; ++c) {
    const double mean = m[c] / n[c];
    var[c] = n[c] * (m2[c] / n[c] - mean * mean); // of the component's total mass
  }
  const double se = std::sqrt(std::pow(1 - f0, 2) * var[0] + f0 * f0 * var[1]) / total;
  EXPECT_NEAR(f0, 0.5, 4 * se + 0.5 / 8000); // + one sphere's share of rounding the counts
  const SizeReport r = size_report(g, cloud);
  EXPECT_EQ(r.fractions, SizeBasis::Mass);
  EXPECT_NEAR(r.components[0].requested_mass_fraction, 0.5, 1e-12);
  EXPECT_NEAR(r.components[0].generated_mass_fraction, f0, 1e-12);
  EXPECT_NEAR(r.components[0].requested_number_fraction, share0, 1e-6);
  // By number instead, the same fractions give the spheres half and half.
  std::string by_number = kMassMix;
  by_number.replace(by_number.find("fractions = \"mass\""), 18, "fractions = \"number\"");
  EXPECT_EQ(component_counts(parse_generate(by_number).generate), (std::vector<long>{4000, 4000}));
}

TEST(SizeDistribution, CloudsRepeatBySeedLieInsideAndDoNotTouch) {
  std::string text = kNumberMix;
  text.replace(text.find("count = 10001"), 13, "count = 3000");
  const Scene a = parse_generate(text), b = parse_generate(text);
  std::string other = text;
  other.replace(other.find("seed = 5"), 8, "seed = 6");
  const Scene c = parse_generate(other);
  ASSERT_EQ(a.particles.size(), 3000u);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_EQ(a.particles[i].radius, b.particles[i].radius);
    EXPECT_EQ(a.particles[i].position, b.particles[i].position);
    EXPECT_EQ(a.particles[i].material, b.particles[i].material);
    differ += a.particles[i].position != c.particles[i].position;
  }
  EXPECT_EQ(differ, a.particles.size());
  const Scene mass_mix = parse_generate(kMassMix);
  for (const Scene* s : {&a, &mass_mix}) {
    const auto& ps = s->particles;
    for (const Particle& p : ps)
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(p.position[k] - p.radius, s->generate.region_min[k]);
        EXPECT_LE(p.position[k] + p.radius, s->generate.region_max[k]);
      }
    for (std::size_t i = 0; i < std::min<std::size_t>(ps.size(), 3000); ++i)
      for (std::size_t j = i + 1; j < std::min<std::size_t>(ps.size(), 3000); ++j) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k)
          d2 += std::pow(ps[i].position[k] - ps[j].position[k], 2);
        ASSERT_GT(std::sqrt(d2), ps[i].radius + ps[j].radius) << i << " " << j;
      }
  }
}

// --- refusals -----------------------------------------------------------------------------------

namespace {

// "line:column" of the n-th occurrence (from 0) of `needle` in the whole scene text.
std::string place(const std::string& generate, const std::string& needle, int n = 0) {
  const std::string text = kHead + generate;
  std::size_t at = text.find(needle);
  for (int k = 0; k < n && at != std::string::npos; ++k)
    at = text.find(needle, at + 1);
  if (at == std::string::npos)
    return "?";
  const std::size_t line = std::count(text.begin(), text.begin() + at, '\n') + 1;
  const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
  const std::size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
  return std::to_string(line) + ":" + std::to_string(column);
}

struct Refusal {
  std::string generate;     // the [generate] text
  std::string at;           // where the message points: the first character of this text...
  int occurrence;           // ...its n-th occurrence
  std::string path_and_why; // "generate.x: why" (a prefix of the message's rest)
};

std::string two(const std::string& first, const std::string& second, const std::string& top = "") {
  return "[generate]\ncount = 100\n" + top + kRegion + "[[generate.components]]\n" + first +
         "[[generate.components]]\n" + second;
}

} // namespace

TEST(SizeDistribution, RefusalsNameTheKeyLineAndColumn) {
  const std::string glass = "material = \"glass\"\nfraction = 0.5\ndiameter = [0.001, 0.002]\n";
  const std::string steel = "material = \"steel\"\nfraction = 0.5\ndiameter = [0.001, 0.002]\n";
  const std::string normal = "distribution = \"normal\"\nmean = 0.002\nsd = 0.0005\n";
  const std::vector<Refusal> cases = {
      // Fractions that do not sum to 1 (saying the sum), and a component without one.
      {two(glass, "material = \"steel\"\nfraction = 0.4\ndiameter = [0.001, 0.002]\n"),
       "[[generate.components]]", 0,
       "generate.components: the components' fractions (by number) sum to 0.9, not 1"},
      {two(glass, "material = \"steel\"\ndiameter = [0.001, 0.002]\n", "fractions = \"mass\"\n"),
       "[[generate.components]]", 1, "generate.components[1].fraction: required key missing"},
      {two(glass, "material = \"steel\"\nfraction = 0\ndiameter = [0.001, 0.002]\n"), "0\ndiameter",
       0, "generate.components[1].fraction: must be in (0, 1] (got 0)"},
      {single("distribution = \"table\"\ntable = [[0.001, 0.5], [0.002, 0.3]]\n"), "[[0.001", 0,
       "generate.table: the fractions sum to 0.8, not 1"},
      // Sizes and sd that are not positive; min > max.
      {single("diameter = [-0.001, 0.002]\n"), "-0.001", 0,
       "generate.diameter[0]: must be > 0 (got -0.001)"},
      {single("diameter = [0.001, 0]\n"), "0]", 0, "generate.diameter[1]: must be > 0 (got 0)"},
      {single("diameter = [0.002, 0.001]\n"), "[0.002, 0.001]", 0,
       "generate.diameter: min must be <= max (got [0.002, 0.001])"},
      {single("distribution = \"normal\"\nmean = 0.002\nsd = 0\ndiameter = [0.001, 0.003]\n"),
       "0\ndiameter", 0, "generate.sd: must be > 0 (got 0)"},
      {single("distribution = \"lognormal\"\nmean = -0.002\nsd = 0.001\ndiameter = [0.001, "
              "0.003]\n"),
       "-0.002", 0, "generate.mean: must be > 0 (got -0.002)"},
      {single("distribution = \"normal\"\nmean = 0.002\nsd = 0.001\ndiameter = [0.002, 0.002]\n"),
       "[0.002, 0.002]", 0,
       "generate.diameter: the cut-offs of distribution = \"normal\" must have min < max"},
      // The mean outside the cut-offs; cut-offs that keep almost nothing.
      {single(normal + "diameter = [0.0025, 0.003]\n"), "0.002\n", 0,
       "generate.mean: must lie within the cut-offs generate.diameter = [0.0025, 0.003] (got "
       "0.002)"},
      {single(
           "distribution = \"normal\"\nmean = 0.002\nsd = 0.001\ndiameter = [0.002, 0.0020005]\n"),
       "[0.002, 0.0020005]", 0,
       "generate.diameter: the cut-offs keep only 0.01995% of the distribution, less than 0.1%"},
      // Table entries not positive, repeated, or not pairs.
      {single("distribution = \"table\"\ntable = [[0.001, 0.5], [0.002, 0]]\n"), "0]]", 0,
       "generate.table[1][1]: must be > 0 (got 0)"},
      {single("distribution = \"table\"\ntable = [[-0.001, 0.5], [0.002, 0.5]]\n"), "-0.001", 0,
       "generate.table[0][0]: must be > 0 (got -0.001)"},
      {single("distribution = \"table\"\ntable = [[0.002, 0.5], [0.002, 0.5]]\n"), "0.002", 1,
       "generate.table[1][0]: diameter 0.002 is already given in generate.table[0]"},
      {single("distribution = \"table\"\ntable = [[0.002, 0.5], 0.5]\n"), "0.5]\n", 0,
       "generate.table[1]: expected an array of 2 numbers ([diameter, fraction]), got float"},
      {single("distribution = \"table\"\ntable = []\n"), "[]", 0,
       "generate.table: must list at least one [diameter, fraction] pair"},
      // Unknown names; keys a distribution does not use.
      {single("distribution = \"lognorm\"\ndiameter = [0.001, 0.002]\n"), "\"lognorm\"", 0,
       "generate.distribution: must be one of \"uniform\", \"normal\", \"lognormal\", \"table\" "
       "(got \"lognorm\") (did you mean \"lognormal\"?)"},
      {single("basis = \"volume\"\ndiameter = [0.001, 0.002]\n"), "\"volume\"", 0,
       "generate.basis: must be one of \"number\", \"mass\" (got \"volume\")"},
      {two(glass, steel, "fractions = \"weight\"\n"), "\"weight\"", 0,
       "generate.fractions: must be one of \"number\", \"mass\""},
      {single("mean = 0.0015\ndiameter = [0.001, 0.002]\n"), "0.0015", 0,
       "generate.mean: only for distribution = \"normal\" or \"lognormal\", not distribution = "
       "\"uniform\" (the default)"},
      {single("distribution = \"table\"\nsd = 0.001\ntable = [[0.001, 1]]\n"), "0.001\n", 0,
       "generate.sd: only for distribution = \"normal\" or \"lognormal\", not distribution = "
       "\"table\""},
      {single("distribution = \"table\"\ndiameter = [0.001, 0.002]\ntable = [[0.001, 1]]\n"),
       "[0.001, 0.002]", 0,
       "generate.diameter: not used by distribution = \"table\": its diameters are the table's"},
      {single(normal + "diameter = [0.001, 0.003]\ntable = [[0.001, 1]]\n"), "[[0.001", 0,
       "generate.table: only for distribution = \"table\", not distribution = \"normal\""},
      {single(normal), "[generate]", 0, "generate.diameter: required key missing"},
      {single("distribution = \"normal\"\nsd = 0.001\ndiameter = [0.001, 0.003]\n"), "[generate]",
       0, "generate.mean: required key missing"},
      // The two forms do not mix; names are unique.
      {"[generate]\nfractions = \"mass\"\nmaterial = \"glass\"\ncount = 10\ndiameter = [0.001, "
       "0.002]\n" +
           std::string(kRegion),
       "\"mass\"", 0, "generate.fractions: only with [[generate.components]]"},
      {two(glass, steel, "material = \"glass\"\n"), "\"glass\"\nregion_min", 0,
       "generate.material: with [[generate.components]], each component gives its own material"},
      {two(glass, glass), "\"glass\"", 2,
       "generate.components[1].material: component name \"glass\" is already used by "
       "generate.components[0] (a component is named after its material unless it has a name)"},
      {two("name = \"a\"\n" + glass, "name = \"a\"\n" + steel), "\"a\"", 1,
       "generate.components[1].name: component name \"a\" is already used by "
       "generate.components[0]"},
      {two("material = \"sand\"\nfraction = 0.5\ndiameter = [0.001, 0.002]\n", steel), "\"sand\"",
       0, "generate.components[0].material: unknown material \"sand\""},
      {two(glass, steel + "colour = \"red\"\n"), "colour", 0,
       "generate.components[1].colour: unknown key"},
      // Wider than the cell list allows, in one component or across a mixture.
      {single("diameter = [0.0002, 0.003]\n"), "[0.0002, 0.003]", 0,
       "generate.diameter: the deposit's diameters span 0.0002 m to 0.003 m, d_max/d_min = 15, "
       "more than 10: the neighbour list's cells are 2 r_max + skin wide"},
      {two(glass, "material = \"steel\"\nfraction = 0.5\ndiameter = [0.002, 0.012]\n"),
       "[0.001, 0.002]", 0,
       "generate.components[0].diameter: the deposit's diameters span 0.001 m "
       "(generate.components[0].diameter) to 0.012 m (generate.components[1].diameter), "
       "d_max/d_min = 12, more than 10"},
      // The region too small for count with the mixture's largest diameter (cells of 1.02 *
      // 0.0045 m: 19^3 = 6859 < 8000; with 0.002 m it would hold 42^3).
      {"[generate]\ncount = 8000\n" + std::string(kRegion) + "[[generate.components]]\n" + glass +
           "[[generate.components]]\nmaterial = \"steel\"\nfraction = 0.5\ndiameter = [0.001, "
           "0.0045]\n",
       "[generate]", 0,
       "generate: the region holds 6859 cells of edge 1.02 * diameter_max, fewer than count = "
       "8000"},
  };
  for (const Refusal& r : cases) {
    SCOPED_TRACE(r.generate);
    const std::string err = error_of(r.generate);
    const std::string prefix = "g.toml:" + place(r.generate, r.at, r.occurrence) + ": ";
    EXPECT_EQ(err.rfind(prefix + r.path_and_why, 0), 0u)
        << "  message: " << err << "\n  wanted:  " << prefix << r.path_and_why;
  }
}

TEST(SizeDistribution, ExampleSceneParsesAsTwoMaterialsByMass) {
  const Scene s = parse_scene_file(ROLLDEM_SOURCE_DIR "/examples/graded_deposit.toml");
  const Generate& g = s.generate;
  ASSERT_TRUE(g.enabled);
  EXPECT_EQ(g.fractions, SizeBasis::Mass);
  ASSERT_EQ(g.components.size(), 2u);
  EXPECT_NE(g.components[0].material, g.components[1].material);
  EXPECT_LE(g.count, 2000);
  const SizeReport r = size_report(g, generate_cloud(g));
  for (std::size_t c = 0; c < 2; ++c)
    EXPECT_NEAR(r.components[c].generated_mass_fraction, r.components[c].requested_mass_fraction,
                0.05);
}

TEST(SizeDistribution, QuickOverlayChangesAComponentByName) {
  const std::string text = std::string(kHead) + kNumberMix +
                           "[quick.generate]\ncount = 500\n[[quick.generate.components]]\n"
                           "name = \"coarse\"\ndiameter = [0.0015, 0.002]\n";
  const Scene full = parse_scene_string(text, "g.toml");
  const Scene quick = parse_scene_string(text, "g.toml", true);
  EXPECT_EQ(full.generate.count, 10001);
  EXPECT_EQ(quick.generate.count, 500);
  EXPECT_EQ(quick.generate.components.at(0).diameter_max, 0.002);
  EXPECT_EQ(quick.generate.components.at(1).diameter_max, 0.0025);
  // A component without a name cannot be changed under [quick]: the message says so.
  const std::string unnamed = std::string(kHead) + kNumberMix +
                              "[[quick.generate.components]]\nname = \"steel\"\nfraction = 0.5\n";
  try {
    parse_scene_string(unnamed, "g.toml", true);
    ADD_FAILURE() << "parsed";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("quick.generate.components[0].name"), std::string::npos)
        << e.what();
  }
}
