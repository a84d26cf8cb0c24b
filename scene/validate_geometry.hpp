// Geometry checks on a parsed scene (host only). parse_scene.cpp turns a finding into a SceneError
// with the offending particle's line and column; the limits are documented in docs/scene-file.md.
#pragma once
#include "scene/scene.hpp"

#include <cstddef>
#include <optional>

namespace rolldem::scene::detail {

// A particle whose centre lies closer to a plane wall than kWallClearance * radius.
struct WallOverlap {
  std::size_t particle;
  std::size_t wall;
  double distance; // signed distance of the centre from the plane (positive on the normal side)
};

// Two particles overlapping by more than kPairOverlap * the smaller radius; first < second.
struct PairOverlap {
  std::size_t first;
  std::size_t second;
  double overlap; // r_first + r_second - centre distance
};

inline constexpr double kWallClearance = 0.99; // particle may sink at most 1% of r into a wall
inline constexpr double kPairOverlap = 0.01;   // pairs may overlap by at most 1% of the smaller r

// The first particle (in file order) too deep in some wall, checking walls in file order.
std::optional<WallOverlap> find_wall_overlap(const Scene& scene);

// The lexicographically smallest (first, second) pair overlapping by more than `fraction` of the
// smaller radius. Uses a uniform grid hash, so it costs O(N log N) for scenes whose radii are
// within a factor of ~8 of each other.
std::optional<PairOverlap> find_pair_overlap(const std::vector<Particle>& particles,
                                             double fraction = kPairOverlap);

} // namespace rolldem::scene::detail
