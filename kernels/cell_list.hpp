// Uniform cell binning, count -> scan -> fill (the Cabana LinkedCellList pattern).
// Allocations grow only, so rebuilding every few hundred steps allocates nothing.
#pragma once
#include "periodic_box.hpp"
#include "types.hpp"

#include <cmath>
#include <limits>

namespace rolldem {

template <class ExecSpace>
class CellList {
public:
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using int_view = Kokkos::View<int*, device_type>;

  struct Grid {
    real lo[3];
    real inv_size[3]; // 1 / cell size along each axis (cubic cells unless periodic: L / dims)
    int dims[3];
    // Clamped in floating point before the conversion, so that a non-finite or huge coordinate
    // (a run blowing up, until the watchdog stops it) maps to an edge cell, not to undefined
    // behaviour.
    KOKKOS_INLINE_FUNCTION int coord(real x, int d) const {
      const real c = (x - lo[d]) * inv_size[d];
      return c >= 0 ? (c < dims[d] ? static_cast<int>(c) : dims[d] - 1) : 0;
    }
    KOKKOS_INLINE_FUNCTION int index(int cx, int cy, int cz) const {
      return (cz * dims[1] + cy) * dims[0] + cx;
    }
  };

  Grid grid{};
  int_view cell_offset; // (n_cells + 1): start of each cell in `particles`
  int_view particles;   // particle indices grouped by cell
  int_view cell_of;     // cell of each particle
  int_view cursor;      // fill cursor per cell (scratch)

  int n_cells() const { return grid.dims[0] * grid.dims[1] * grid.dims[2]; }

  // Bins the n first rows of x into cells of edge >= min_cell_size; along a periodic axis of
  // `box` the cells tile the box exactly (positions wrapped into it: kernels/periodic_wrap.hpp).
  template <class PositionView>
  void build(const PositionView& x, int n, real min_cell_size, ExecSpace space = ExecSpace(),
             const PeriodicBox& box = PeriodicBox()) {
    Kokkos::Profiling::pushRegion("rolldem::cell_list");
    bounding_box(x, n, min_cell_size, space, box);
    const int nc = n_cells();
    if (static_cast<int>(cursor.extent(0)) < nc) {
      cursor = int_view("cell_cursor", nc);
      cell_offset = int_view("cell_offset", nc + 1);
    }
    if (static_cast<int>(cell_of.extent(0)) < n) {
      cell_of = int_view("cell_of", n);
      particles = int_view("cell_particles", n);
    }
    auto cur = cursor;
    auto off = cell_offset;
    auto cof = cell_of;
    auto parts = particles;
    const Grid g = grid;
    Kokkos::deep_copy(space, Kokkos::subview(cur, Kokkos::make_pair(0, nc)), 0);
    Kokkos::parallel_for(
        "rolldem::cell_count", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          const int c = g.index(g.coord(x(i, 0), 0), g.coord(x(i, 1), 1), g.coord(x(i, 2), 2));
          cof(i) = c;
          Kokkos::atomic_add(&cur(c), 1); // atomic_increment: deprecated in 4.x
        });
    Kokkos::parallel_scan(
        "rolldem::cell_scan", Kokkos::RangePolicy<ExecSpace>(space, 0, nc),
        KOKKOS_LAMBDA(const int c, int& sum, const bool final) {
          const int count = cur(c);
          if (final) {
            off(c) = sum;
            cur(c) = sum; // becomes the fill cursor
          }
          sum += count;
          if (final && c == nc - 1)
            off(nc) = sum;
        });
    Kokkos::parallel_for(
        "rolldem::cell_fill", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          const int slot = Kokkos::atomic_fetch_add(&cur(cof(i)), 1);
          parts(slot) = i;
        });
    Kokkos::Profiling::popRegion();
  }

  // Public, not private: nvcc refuses a KOKKOS_LAMBDA inside a private or protected member
  // function (CUDA's extended-lambda rules); the same below wherever a member launches one.
  template <class PositionView>
  void bounding_box(const PositionView& x, int n, real min_cell_size, ExecSpace space,
                    const PeriodicBox& box = PeriodicBox()) {
    real lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      if (box.along(d)) {
        lo[d] = box.lo[d];
        hi[d] = box.lo[d] + box.length[d];
        continue;
      }
      Kokkos::MinMaxScalar<real> r;
      Kokkos::parallel_reduce(
          "rolldem::cell_bounds", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
          KOKKOS_LAMBDA(const int i, Kokkos::MinMaxScalar<real>& m) {
            const real xi = x(i, d);
            if (xi - xi != 0)
              return; // nan or inf: left to the watchdog
            if (xi < m.min_val)
              m.min_val = xi;
            if (xi > m.max_val)
              m.max_val = xi;
          },
          Kokkos::MinMax<real>(r));
      lo[d] = r.min_val;
      hi[d] = r.max_val;
      if (!(hi[d] >= lo[d]))
        lo[d] = hi[d] = 0; // no finite coordinate at all
      if (!std::isfinite(hi[d] - lo[d]))
        hi[d] = lo[d] + std::numeric_limits<real>::max();
    }
    // Cap the grid at ~ 4 cells per particle (and at least 1): a stray particle far away must
    // not make the grid huge; cells then just grow.
    real size = min_cell_size;
    const double max_cells = 4.0 * n + 64.0;
    for (;;) {
      double cells = 1;
      for (int d = 0; d < 3; ++d)
        cells *= dims_along(lo[d], hi[d], size, box.along(d));
      if (cells <= max_cells)
        break;
      size *= 1.25;
    }
    for (int d = 0; d < 3; ++d) {
      grid.lo[d] = lo[d];
      grid.dims[d] = static_cast<int>(dims_along(lo[d], hi[d], size, box.along(d)));
      // A periodic axis: dims whole cells of edge L / dims >= size, so that the cells wrap.
      grid.inv_size[d] = box.along(d) ? grid.dims[d] / (hi[d] - lo[d]) : 1 / size;
    }
  }

  // Cells along an axis: enough to cover [lo, hi] with cells of edge size, or along a periodic
  // axis as many whole cells of edge >= size as fit in its length (at least one).
  static double dims_along(real lo, real hi, real size, bool periodic) {
    const double q = std::floor((hi - lo) / size);
    return periodic ? (q > 1 ? q : 1) : q + 1;
  }
};

} // namespace rolldem
