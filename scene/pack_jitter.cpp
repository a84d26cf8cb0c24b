#include "scene/pack_jitter.hpp"

#include "scene/validate_geometry.hpp"

#include <cmath>
#include <random>
#include <string>

namespace rolldem::scene {

std::vector<Particle> jittered(const std::vector<Particle>& particles, double amplitude,
                               std::uint64_t seed, double max_overlap_fraction) {
  if (!(amplitude >= 0) || !std::isfinite(amplitude))
    throw SceneError("jitter: the amplitude must be a finite number >= 0 (got " +
                     std::to_string(amplitude) + ")");
  std::vector<Particle> out = particles;
  std::mt19937_64 rng(seed);
  // By hand rather than std::uniform_real_distribution, whose algorithm the standard leaves to
  // the library: the same seed must give the same pack everywhere.
  const auto uniform = [&] {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53; // [0, 1)
    return amplitude * (2 * u - 1);
  };
  for (Particle& p : out)
    for (double& c : p.position)
      c += uniform();
  if (const auto hit = detail::find_pair_overlap(out, max_overlap_fraction))
    throw SceneError("jitter: particles " + std::to_string(hit->first) + " and " +
                     std::to_string(hit->second) + " of the jittered pack (seed " +
                     std::to_string(seed) + ") overlap by " + std::to_string(hit->overlap) +
                     " m, beyond the scene's limit of " + std::to_string(max_overlap_fraction) +
                     " of the smaller radius");
  return out;
}

} // namespace rolldem::scene
