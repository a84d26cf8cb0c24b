// Reproducible random clouds of non-overlapping spheres for deposition ([generate]).
#pragma once
#include "scene.hpp"

#include <vector>

namespace rolldem::scene {

// One sphere per cubic cell of edge 1.02 d_max tiling the region, filled x fastest, then y,
// then z (bottom up); each sphere is jittered randomly inside its cell, so none overlap.
// Diameters are uniform in [d_min, d_max]. The random stream is std::mt19937_64 seeded with
// `seed`, mapped to [0, 1) by its top 53 bits, so a seed gives the same cloud everywhere.
// Throws SceneError if the region holds fewer than `count` cells.
std::vector<Particle> generate_particles(const Generate& g);

} // namespace rolldem::scene
