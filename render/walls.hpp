// Walls are infinite planes; a frame shows each one clipped to the fitted box.
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

namespace rolldem::render {

// The polygon where the plane through `point` with normal `normal` cuts the box [lo, hi], its
// vertices in order around it. Empty if the plane misses the box; 2 points if it only touches an
// edge. A plane lying on a face of the box gives that face.
std::vector<Eigen::Vector3d> clip_plane_to_box(const std::array<double, 3>& point,
                                               const std::array<double, 3>& normal,
                                               const std::array<double, 3>& lo,
                                               const std::array<double, 3>& hi);

} // namespace rolldem::render
