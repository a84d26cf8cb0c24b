// Reproducible random clouds of non-overlapping spheres for deposition ([generate]).
#pragma once
#include "scene.hpp"

#include <vector>

namespace rolldem::scene {

// One sphere per cubic cell of edge 1.02 d_max (the largest diameter of any component) tiling
// the region, filled x fastest, then y, then z (bottom up); each sphere is jittered randomly
// inside its cell, so none overlap. The random stream is std::mt19937_64 seeded with `seed`,
// mapped to [0, 1) by its top 53 bits, so a seed gives the same cloud everywhere. With two or
// more components the stream first shuffles which cell gets which component; then, cell by
// cell, the sphere's diameter (size_distribution.hpp: uniform by number takes one number of
// the stream, d_min + (d_max - d_min) u) and its three offsets. The form without components
// thus draws exactly as it always has. Throws SceneError if the region holds fewer than `count`
// cells.
std::vector<Particle> generate_particles(const Generate& g);

} // namespace rolldem::scene
