//! Size distributions of [generate] (size_distribution.hpp).
#include "scene/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace rolldem::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cube(double x) {
  return x * x * x;
}

// Standard normal CDF.
double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

// The uniform stream of generate_particles: std::mt19937_64's top 53 bits in [0, 1).
class Uniform01 {
public:
  explicit Uniform01(unsigned long long seed) : rng_(seed) {}
  double operator()() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

private:
  std::mt19937_64 rng_;
};

// Draws one component's diameters. Uniform by number takes one number of the stream (the draw
// of the form without components, unchanged); the others reject draws outside the cut-offs and,
// by mass, keep a draw d with probability (d_min / d)^3 (number density = mass density / d^3).
class DiameterSampler {
public:
  explicit DiameterSampler(const SizeComponent& c) : c_(c) {
    if (c.distribution == SizeDistribution::Lognormal)
      lognormal_parameters(c.mean, c.sd, mu_, sigma_);
    if (c.distribution == SizeDistribution::Table) {
      double sum = 0;
      for (const auto& [d, f] : c.table) {
        sum += c.basis == SizeBasis::Mass ? f / cube(d) : f;
        cumulative_.push_back(sum);
      }
      for (double& x : cumulative_)
        x /= sum;
    }
  }

  double operator()(Uniform01& u) const {
    const double a = c_.diameter_min, b = c_.diameter_max;
    const bool by_mass = c_.basis == SizeBasis::Mass;
    switch (c_.distribution) {
    case SizeDistribution::Table: {
      const double x = u();
      const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), x);
      const std::size_t i = std::min<std::size_t>(it - cumulative_.begin(), c_.table.size() - 1);
      return c_.table[i][0];
    }
    case SizeDistribution::Uniform:
      for (;;) {
        const double d = a + (b - a) * u();
        if (!by_mass || u() < cube(a / d))
          return d;
      }
    default:
      for (;;) {
        // Box-Muller, one of the pair: z ~ N(0, 1).
        const double u1 = u(), u2 = u();
        const double z = std::sqrt(-2 * std::log(1 - u1)) * std::cos(2 * kPi * u2);
        const double d = c_.distribution == SizeDistribution::Normal ? c_.mean + c_.sd * z
                                                                     : std::exp(mu_ + sigma_ * z);
        if (!(d >= a && d <= b))
          continue;
        if (!by_mass || u() < cube(a / d))
          return d;
      }
    }
  }

private:
  const SizeComponent& c_;
  double mu_ = 0, sigma_ = 0;
  std::vector<double> cumulative_; // tables: the number distribution's CDF
};

// The smallest d with at least `share` of the mass at or below it; `sorted`: (d, mass) by d.
double mass_percentile(const std::vector<std::pair<double, double>>& sorted, double total,
                       double share) {
  double sum = 0;
  for (const auto& [d, m] : sorted) {
    sum += m;
    if (sum >= share * total)
      return d;
  }
  return sorted.empty() ? 0 : sorted.back().first;
}

} // namespace

const char* distribution_name(SizeDistribution d) {
  switch (d) {
  case SizeDistribution::Normal:
    return "normal";
  case SizeDistribution::Lognormal:
    return "lognormal";
  case SizeDistribution::Table:
    return "table";
  default:
    return "uniform";
  }
}

const char* basis_name(SizeBasis b) {
  return b == SizeBasis::Mass ? "mass" : "number";
}

void lognormal_parameters(double mean, double sd, double& mu, double& sigma) {
  const double s2 = std::log1p(sd * sd / (mean * mean));
  sigma = std::sqrt(s2);
  mu = std::log(mean) - s2 / 2;
}

std::vector<SizeComponent> size_components(const Generate& g) {
  if (!g.components.empty())
    return g.components;
  SizeComponent c;
  c.name = c.material = g.material;
  c.diameter_min = g.diameter_min;
  c.diameter_max = g.diameter_max;
  return {c};
}

ComponentMoments component_moments(const SizeComponent& c) {
  ComponentMoments out;
  const bool by_mass = c.basis == SizeBasis::Mass;
  // s[k] = the integral of n(d) d^k over the number density n (unnormalized), k = 0..5.
  double s[6] = {0, 0, 0, 0, 0, 0};
  if (c.distribution == SizeDistribution::Table) {
    for (const auto& [d, f] : c.table) {
      const double n = by_mass ? f / cube(d) : f;
      for (int k = 0; k < 6; ++k)
        s[k] += n * std::pow(d, k);
    }
  } else {
    // Quadrature variable y (d, or ln d for the lognormal) and the unnormalized density f of the
    // requested distribution in y; n = f, or f / d^3 by mass.
    const bool log = c.distribution == SizeDistribution::Lognormal;
    double center = 0, width = 0; // of the Gaussian in y
    if (c.distribution == SizeDistribution::Normal) {
      center = c.mean;
      width = c.sd;
    } else if (log) {
      lognormal_parameters(c.mean, c.sd, center, width);
    }
    double lo = log ? std::log(c.diameter_min) : c.diameter_min;
    double hi = log ? std::log(c.diameter_max) : c.diameter_max;
    if (c.distribution != SizeDistribution::Uniform) {
      out.kept = normal_cdf((hi - center) / width) - normal_cdf((lo - center) / width);
      lo = std::max(lo, center - 12 * width); // beyond, the density is below 1e-31 of its peak
      hi = std::min(hi, center + 12 * width);
    }
    double f_total = 0; // the integral of f, for the acceptance of the mass basis
    const int intervals = 4096;
    const double h = (hi - lo) / intervals;
    for (int i = 0; i <= intervals && hi > lo; ++i) {
      const double y = lo + h * i, d = log ? std::exp(y) : y;
      double f = 1;
      if (c.distribution != SizeDistribution::Uniform) {
        const double z = (y - center) / width;
        f = std::exp(-0.5 * z * z);
      }
      const double weight = (i == 0 || i == intervals ? 1 : i % 2 ? 4 : 2) * h / 3;
      const double n = by_mass ? f / cube(d) : f;
      f_total += weight * f;
      double dk = 1;
      for (int k = 0; k < 6; ++k, dk *= d)
        s[k] += weight * n * dk;
    }
    if (!(hi > lo) || !(s[0] > 0)) { // nothing kept (the parser refuses it)
      out.kept = out.acceptance = 0;
      const double mid = 0.5 * (c.diameter_min + c.diameter_max);
      out.number_mean = out.mass_mean = mid;
      out.mean_d3 = cube(mid);
      out.sphere_mass = c.density * kPi / 6 * out.mean_d3;
      return out;
    }
    out.acceptance = out.kept * (by_mass ? cube(c.diameter_min) * s[0] / f_total : 1);
  }
  const double n_m1 = s[1] / s[0], n_m2 = s[2] / s[0];
  const double w_m1 = s[4] / s[3], w_m2 = s[5] / s[3];
  out.number_mean = n_m1;
  out.number_sd = std::sqrt(std::max(0.0, n_m2 - n_m1 * n_m1));
  out.mass_mean = w_m1;
  out.mass_sd = std::sqrt(std::max(0.0, w_m2 - w_m1 * w_m1));
  out.mean_d3 = s[3] / s[0];
  out.sphere_mass = c.density * kPi / 6 * out.mean_d3;
  return out;
}

std::vector<double> number_shares(const Generate& g) {
  const std::vector<SizeComponent> cs = size_components(g);
  std::vector<double> out;
  if (cs.size() == 1)
    return {1.0};
  double sum = 0;
  for (const SizeComponent& c : cs) {
    const double share =
        g.fractions == SizeBasis::Mass ? c.fraction / component_moments(c).sphere_mass : c.fraction;
    out.push_back(share);
    sum += share;
  }
  for (double& x : out)
    x /= sum;
  return out;
}

std::vector<long> component_counts(const Generate& g) {
  const std::vector<double> shares = number_shares(g);
  std::vector<long> out(shares.size());
  std::vector<std::pair<double, std::size_t>> remainders;
  long left = g.count;
  for (std::size_t c = 0; c < shares.size(); ++c) {
    const double exact = shares[c] * g.count;
    out[c] = std::min<long>(left, static_cast<long>(std::floor(exact)));
    left -= out[c];
    remainders.emplace_back(exact - std::floor(exact), c);
  }
  // Largest remainder first; on a tie the earlier component.
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  for (std::size_t k = 0; left > 0; k = (k + 1) % remainders.size(), --left)
    ++out[remainders[k].second];
  return out;
}

GeneratedCloud generate_cloud(const Generate& g) {
  const std::vector<SizeComponent> cs = size_components(g);
  double d_max = 0;
  for (const SizeComponent& c : cs)
    d_max = std::max(d_max, c.diameter_max);
  const double cell = 1.02 * d_max;
  long dims[3];
  for (int d = 0; d < 3; ++d)
    dims[d] = static_cast<long>(std::floor((g.region_max[d] - g.region_min[d]) / cell));
  const long cells = dims[0] * dims[1] * dims[2];
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || cells < g.count)
    throw SceneError(
        "generate: the region holds " + std::to_string(cells > 0 ? cells : 0) +
        " cells of edge 1.02 * diameter_max, fewer than count = " + std::to_string(g.count));
  Uniform01 uniform(g.seed);
  GeneratedCloud out;
  // Which component each cell gets: blocks in component order, then (with two or more) a
  // Fisher-Yates shuffle on the same stream, so the components are mixed through the region.
  const std::vector<long> counts = component_counts(g);
  out.component.reserve(g.count);
  for (std::size_t c = 0; c < counts.size(); ++c)
    out.component.insert(out.component.end(), counts[c], static_cast<int>(c));
  if (cs.size() > 1)
    for (long i = g.count - 1; i > 0; --i) {
      const long j = std::min(i, static_cast<long>(uniform() * static_cast<double>(i + 1)));
      std::swap(out.component[i], out.component[j]);
    }
  std::vector<DiameterSampler> samplers;
  samplers.reserve(cs.size());
  for (const SizeComponent& c : cs)
    samplers.emplace_back(c);
  out.particles.reserve(g.count);
  for (long k = 0; k < g.count; ++k) {
    const long c[3] = {k % dims[0], (k / dims[0]) % dims[1], k / (dims[0] * dims[1])};
    const SizeComponent& comp = cs[out.component[k]];
    Particle p;
    const double diameter = samplers[out.component[k]](uniform);
    p.radius = 0.5 * diameter;
    for (int d = 0; d < 3; ++d) {
      const double center = g.region_min[d] + (c[d] + 0.5) * cell;
      const double play = 0.5 * (cell - diameter); // free space on each side in the cell
      p.position[d] = center + play * (2 * uniform() - 1);
    }
    p.material = comp.material;
    out.particles.push_back(std::move(p));
  }
  return out;
}

SizeReport size_report(const Generate& g, const GeneratedCloud& cloud) {
  const std::vector<SizeComponent> cs = size_components(g);
  const std::vector<double> shares = number_shares(g);
  SizeReport out;
  out.count = static_cast<long>(cloud.particles.size());
  out.fractions = g.fractions;
  std::vector<ComponentMoments> moments;
  double requested_mass = 0;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    moments.push_back(component_moments(cs[c]));
    requested_mass += shares[c] * moments.back().sphere_mass;
  }
  std::vector<std::vector<std::pair<double, double>>> by_component(cs.size()); // (d, mass)
  std::vector<std::pair<double, double>> all;
  double total_mass = 0;
  for (std::size_t i = 0; i < cloud.particles.size(); ++i) {
    const int c = cloud.component[i];
    const double d = 2 * cloud.particles[i].radius;
    const double m = cs[c].density * kPi / 6 * cube(d);
    by_component[c].emplace_back(d, m);
    all.emplace_back(d, m);
    total_mass += m;
  }
  std::sort(all.begin(), all.end());
  out.d10 = mass_percentile(all, total_mass, 0.1);
  out.d50 = mass_percentile(all, total_mass, 0.5);
  out.d90 = mass_percentile(all, total_mass, 0.9);
  for (std::size_t c = 0; c < cs.size(); ++c) {
    SizeReport::Component r;
    r.name = cs[c].name;
    r.material = cs[c].material;
    r.distribution = cs[c].distribution;
    r.basis = cs[c].basis;
    auto& sample = by_component[c];
    r.count = static_cast<long>(sample.size());
    r.requested_number_fraction = shares[c];
    r.requested_mass_fraction =
        requested_mass > 0 ? shares[c] * moments[c].sphere_mass / requested_mass : shares[c];
    r.generated_number_fraction = out.count > 0 ? static_cast<double>(r.count) / out.count : 0;
    const bool by_mass = cs[c].basis == SizeBasis::Mass;
    r.requested_mean = by_mass ? moments[c].mass_mean : moments[c].number_mean;
    r.requested_sd = by_mass ? moments[c].mass_sd : moments[c].number_sd;
    // The sample's mean and sd in the component's basis: weights 1, or d^3 (one density).
    double w = 0, w1 = 0, w2 = 0, mass = 0;
    for (const auto& [d, m] : sample) {
      const double weight = by_mass ? cube(d) : 1;
      w += weight;
      w1 += weight * d;
      w2 += weight * d * d;
      mass += m;
    }
    if (w > 0) {
      r.generated_mean = w1 / w;
      r.generated_sd = std::sqrt(std::max(0.0, w2 / w - r.generated_mean * r.generated_mean));
    }
    r.generated_mass_fraction = total_mass > 0 ? mass / total_mass : 0;
    std::sort(sample.begin(), sample.end());
    r.d10 = mass_percentile(sample, mass, 0.1);
    r.d50 = mass_percentile(sample, mass, 0.5);
    r.d90 = mass_percentile(sample, mass, 0.9);
    out.components.push_back(std::move(r));
  }
  return out;
}

} // namespace rolldem::scene
