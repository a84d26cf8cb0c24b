#include "generate_particles.hpp"

#include "size_distribution.hpp"

namespace rolldem::scene {

std::vector<Particle> generate_particles(const Generate& g) {
  return generate_cloud(g).particles;
}

} // namespace rolldem::scene
