// An ensemble's packs: the saved pack with every centre moved by a tiny random amount. A settled
// pack pushed by a wall is chaotic (docs/results.md, the noise floor), so one pack's P(t) is one
// sample; members that differ by 1e-9 m, far below any physical scale, give the spread.
#pragma once
#include "scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace rolldem::scene {

//! The default amplitude [m] per coordinate: 1e-9 m, ~1e-6 of a 1.5 mm sphere's radius.
inline constexpr double kDefaultJitter = 1e-9;

//! `particles` with each centre coordinate moved by a uniform amount in [-amplitude, amplitude],
//! drawn from one mt19937_64 stream seeded by `seed`, in particle order: the same seed gives
//! the same pack on every machine. Throws SceneError if a pair then overlaps by more than
//! `max_overlap_fraction` of the smaller radius (the watchdog's limit: the member would fail at
//! its first check) or if the amplitude is negative or not finite.
std::vector<Particle> jittered(const std::vector<Particle>& particles, double amplitude,
                               std::uint64_t seed, double max_overlap_fraction);

} // namespace rolldem::scene
