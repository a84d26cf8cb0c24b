// Touching contacts per particle, for output (the VTK files' contact_count): pairs with
// |x_i - x_j| < r_i + r_j, the pair launch's own test, and walls with (x_i - p) . n < r_i, the
// wall loop's. Each particle counts its row of the half list and its column (contact_index.hpp),
// so it writes only its own entry: no atomics, as in every other kernel. The list holds every
// touching pair between two steps (a particle moves less than skin/2 before a rebuild), so the
// count is exact without a search. Templated on the View types it reads, not on Simulation.
#pragma once
#include "periodic_box.hpp"
#include "walls.hpp"

#include <Kokkos_Core.hpp>

namespace rolldem {

//! count(i) for i < n: touching particles and walls of particle i. offset, row_count, neighbors:
//! the CSR rows of the half list; col_offset, col_slot, owner: its contact index; all of one
//! build for the current particle order. image, box: the slots' periodic images (image empty
//! when no axis is periodic); a column's partner is the slot's owner, shifted the other way.
template <class PositionView, class RadiusView, class IndexView, class CountView, class ImageView>
void contact_count(const PositionView& x, const RadiusView& radius, const IndexView& offset,
                   const IndexView& row_count, const IndexView& neighbors,
                   const IndexView& col_offset, const IndexView& col_slot, const IndexView& owner,
                   const WallSet& walls, int n, const CountView& count, const ImageView& image,
                   const PeriodicBox& box) {
  using exec = typename CountView::execution_space;
  using T = typename PositionView::non_const_value_type;
  const bool periodic = box.any();
  Kokkos::parallel_for(
      "rolldem::contact_count", Kokkos::RangePolicy<exec>(0, n), KOKKOS_LAMBDA(const int i) {
        const T xi = x(i, 0), yi = x(i, 1), zi = x(i, 2), ri = radius(i);
        const auto touches = [&](const int j, const int slot, const T sign) {
          const Vec3T<T> sh = periodic ? box.shift<T>(image(slot)) : Vec3T<T>{0, 0, 0};
          const T dx = (x(j, 0) + sign * sh.x) - xi, dy = (x(j, 1) + sign * sh.y) - yi,
                  dz = (x(j, 2) + sign * sh.z) - zi, rs = ri + radius(j);
          return dx * dx + dy * dy + dz * dz < rs * rs;
        };
        int c = 0;
        for (int k = offset(i); k < offset(i) + row_count(i); ++k)
          c += touches(neighbors(k), k, T(1));
        for (int k = col_offset(i); k < col_offset(i + 1); ++k)
          c += touches(owner(col_slot(k)), col_slot(k), T(-1));
        for (int w = 0; w < walls.n; ++w) {
          const WallParams& wall = walls.w[w];
          const T dist = (xi - wall.point.x) * wall.normal.x + (yi - wall.point.y) * wall.normal.y +
                         (zi - wall.point.z) * wall.normal.z;
          c += dist < ri;
        }
        count(i) = c;
      });
}

} // namespace rolldem
