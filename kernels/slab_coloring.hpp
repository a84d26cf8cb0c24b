// Race-free, deterministic order for the half-list force kernel on CPU backends.
// The domain is cut into slabs along its longest axis, each at least one list cutoff thick, so a
// pair of the list joins particles of the same or of adjacent slabs. The force kernel writes to
// both particles of a pair; slabs s and s + 3 write to disjoint sets ({s-1, s, s+1} and
// {s+2, s+3, s+4}), so the slabs of one colour (s mod 3) run in parallel without atomics. Each
// slab is walked by one thread in ascending particle index, and the three colours run one after
// the other: every force sum has the same order for any thread count (Serial == OpenMP bit for
// bit). Built on the host at each list rebuild: only for memory spaces the host can read.
#pragma once
#include "host_grid.hpp"
#include "types.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rolldem {

template <class ExecSpace>
class SlabColoring {
public:
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  static constexpr int kColors = 3;

  Kokkos::View<int*, device_type> order;       // particles grouped by slab, ascending within
  Kokkos::View<int*, device_type> slab_offset; // (n_slabs + 1) start of each slab in `order`
  int n_slabs = 0;
  int axis = 0;

  // Slabs of thickness >= cutoff along the longest extent of the n first rows of x.
  template <class PositionView>
  void build(const PositionView& x, int n, real cutoff) {
    Kokkos::Profiling::pushRegion("rolldem::slab_coloring");
    real lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], x(i, d));
        hi[d] = std::max(hi[d], x(i, d));
      }
    axis = 0;
    for (int d = 1; d < 3; ++d)
      if (hi[d] - lo[d] > hi[axis] - lo[axis])
        axis = d;
    const real extent = n > 0 ? hi[axis] - lo[axis] : 0;
    // At most one slab per particle: more would be empty (and a blown-up run's extent is huge).
    n_slabs = grid_cells(extent, cutoff, n);
    const real inv_width = n_slabs / std::max(extent, real(1e-300));
    // Counting sort by slab, stable in the particle index.
    std::vector<int> slab(n), offset(n_slabs + 1, 0);
    for (int i = 0; i < n; ++i) {
      const int s = grid_coord((x(i, axis) - lo[axis]) * inv_width, n_slabs);
      slab[i] = s;
      ++offset[s + 1];
    }
    for (int s = 0; s < n_slabs; ++s)
      offset[s + 1] += offset[s];
    if (static_cast<int>(order.extent(0)) != n)
      order = Kokkos::View<int*, device_type>("slab_order", n);
    if (static_cast<int>(slab_offset.extent(0)) != n_slabs + 1)
      slab_offset = Kokkos::View<int*, device_type>("slab_offset", n_slabs + 1);
    std::vector<int> cursor(offset.begin(), offset.end() - 1);
    for (int i = 0; i < n; ++i)
      order(cursor[slab[i]]++) = i;
    for (int s = 0; s <= n_slabs; ++s)
      slab_offset(s) = offset[s];
    Kokkos::Profiling::popRegion();
  }

  // Slabs of colour c: c, c + 3, c + 6, ...
  int slabs_of_color(int c) const {
    return c < n_slabs ? (n_slabs - c + kColors - 1) / kColors : 0;
  }
};

} // namespace rolldem
