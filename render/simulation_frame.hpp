//! What a frame of a running Simulation needs besides its Views: the box the camera is fitted
//! to and the walls where they are now. Used by the run's frames and stills and by benchmarks.
#pragma once
#include "kernels/simulation.hpp"
#include "render/render_settings.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace rolldem::render {

//! The particles' extent now, with head room above (0.3 of the height) for material that
//! heaves up during a run.
template <class ExecSpace, class P = DoublePrecision>
void frame_box(const Simulation<ExecSpace, P>& sim, std::array<double, 3>& lo,
               std::array<double, 3>& hi) {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (const auto& p : sim.snapshot())
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.position[d] - p.radius);
      hi[d] = std::max(hi[d], p.position[d] + p.radius);
    }
  hi[2] += 0.3 * (hi[2] - lo[2]);
}

//! The simulation's walls (planes) at their current points.
template <class ExecSpace, class P = DoublePrecision>
std::vector<WallPlane> wall_planes(const Simulation<ExecSpace, P>& sim) {
  std::vector<WallPlane> planes;
  for (int w = 0; w < sim.walls().n; ++w) {
    const Vec3 p = sim.walls().w[w].point, n = sim.walls().w[w].normal;
    planes.push_back({{p.x, p.y, p.z}, {n.x, n.y, n.z}});
  }
  return planes;
}

} // namespace rolldem::render
