//! Size distributions of [generate] (docs/scene-file.md): the requested (truncated)
//! distribution of each component, its exact moments, the counts per component, the sampler of
//! diameters, and the generated sample's statistics against the requested ones. Host only.
#pragma once
#include "scene/scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rolldem::scene {

//! d_max / d_min of a whole deposit at most this: the neighbour list's cells have edge
//! 2 r_max + skin for every sphere, so a cell holds ~(d_max / d_min)^3 of the smallest spheres and
//! a list build tests that many pairs per small sphere (1000 times a monodisperse pack's at 10).
inline constexpr double kMaxDiameterRatio = 10;
//! Normal and lognormal: the cut-offs must keep at least this share of the draws (after the
//! mass basis's rejection too), else sampling by rejection would take too long.
inline constexpr double kMinAcceptance = 1e-3;
//! Fractions must sum to 1 within this.
inline constexpr double kFractionSumTolerance = 1e-6;

//! The components of `g`: its [[generate.components]], or the one uniform component by number
//! of the form without them.
std::vector<SizeComponent> size_components(const Generate& g);

//! What a component's requested (truncated) distribution is, exactly (tables) or by quadrature
//! (continuous distributions, composite Simpson on 4096 intervals, for the lognormal in ln d).
struct ComponentMoments {
  double number_mean = 0, number_sd = 0; //!< m: of d over spheres (the number distribution)
  double mass_mean = 0, mass_sd = 0;     //!< m: of d weighted by sphere mass
  double mean_d3 = 0;                    //!< m^3: E[d^3] over spheres
  double sphere_mass = 0;                //!< kg: density * pi/6 * E[d^3]
  //! Normal and lognormal: share of the untruncated distribution inside the cut-offs; times,
  //! by mass, the rejection's acceptance E[(d_min/d)^3]: the share of draws kept.
  double acceptance = 1;
  double kept = 1; //!< share of the untruncated distribution inside the cut-offs
};
ComponentMoments component_moments(const SizeComponent& c);

//! Lognormal: the parameters of ln d from the diameter's mean and sd (untruncated):
//! sigma^2 = ln(1 + sd^2 / mean^2), mu = ln(mean) - sigma^2 / 2.
void lognormal_parameters(double mean, double sd, double& mu, double& sigma);

//! Each component's share of the spheres: its fraction by number, or (fractions by mass)
//! fraction / sphere_mass normalized.
std::vector<double> number_shares(const Generate& g);
//! Spheres per component: `count` split by number_shares, by largest remainder (ties to the
//! earlier component).
std::vector<long> component_counts(const Generate& g);

//! The cloud and which component each sphere is of.
struct GeneratedCloud {
  std::vector<Particle> particles;
  std::vector<int> component;
};
//! generate_particles with the components (generate_particles.hpp describes the cloud).
GeneratedCloud generate_cloud(const Generate& g);

//! The generated sample against the requested distribution, per component and in all.
struct SizeReport {
  struct Component {
    std::string name, material;
    SizeDistribution distribution = SizeDistribution::Uniform;
    SizeBasis basis = SizeBasis::Number;
    long count = 0;
    double requested_number_fraction = 0, generated_number_fraction = 0;
    double requested_mass_fraction = 0, generated_mass_fraction = 0;
    //! m: mean and sd of d in the component's basis (by number, or weighted by mass)
    double requested_mean = 0, generated_mean = 0, requested_sd = 0, generated_sd = 0;
    double d10 = 0, d50 = 0, d90 = 0; //!< m: the sample's by mass (share of mass below)
  };
  long count = 0;
  SizeBasis fractions = SizeBasis::Number;
  double d10 = 0, d50 = 0, d90 = 0; //!< m: the whole sample's, by mass
  std::vector<Component> components;
};
SizeReport size_report(const Generate& g, const GeneratedCloud& cloud);

const char* distribution_name(SizeDistribution d);
const char* basis_name(SizeBasis b);

} // namespace rolldem::scene
