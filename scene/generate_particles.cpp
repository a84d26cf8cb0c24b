#include "generate_particles.hpp"

#include <cmath>
#include <random>

namespace rolldem::scene {

std::vector<Particle> generate_particles(const Generate& g) {
  const double cell = 1.02 * g.diameter_max;
  long dims[3];
  for (int d = 0; d < 3; ++d)
    dims[d] = static_cast<long>(std::floor((g.region_max[d] - g.region_min[d]) / cell));
  const long cells = dims[0] * dims[1] * dims[2];
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 || cells < g.count)
    throw SceneError(
        "generate: the region holds " + std::to_string(cells > 0 ? cells : 0) +
        " cells of edge 1.02 * diameter_max, fewer than count = " + std::to_string(g.count));
  std::mt19937_64 rng(g.seed);
  auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Particle> out;
  out.reserve(g.count);
  for (long k = 0; k < g.count; ++k) {
    const long c[3] = {k % dims[0], (k / dims[0]) % dims[1], k / (dims[0] * dims[1])};
    Particle p;
    const double diameter = g.diameter_min + (g.diameter_max - g.diameter_min) * uniform();
    p.radius = 0.5 * diameter;
    for (int d = 0; d < 3; ++d) {
      const double center = g.region_min[d] + (c[d] + 0.5) * cell;
      const double play = 0.5 * (cell - diameter); // free space on each side in the cell
      p.position[d] = center + play * (2 * uniform() - 1);
    }
    p.material = g.material;
    out.push_back(std::move(p));
  }
  return out;
}

} // namespace rolldem::scene
