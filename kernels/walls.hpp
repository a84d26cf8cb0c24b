// Infinite plane walls, passed to kernels by value (a handful of them), so moving a wall is a
// host-side update with no device copy.
#pragma once
#include "types.hpp"

namespace rolldem {

constexpr int kMaxWalls = 16;

struct WallParams {
  Vec3 point;    // a point on the plane (moves with the wall)
  Vec3 normal;   // unit, points into the material
  Vec3 velocity; // current velocity
  int material;
};

struct WallSet {
  int n = 0;
  WallParams w[kMaxWalls];
};

} // namespace rolldem
