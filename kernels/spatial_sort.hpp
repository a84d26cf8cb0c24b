// Periodic spatial sorting of the particles for cache locality: neighbours in space become
// neighbours in memory, so the pair launch's loads of x_j, v_j, ... hit the cache. The order is
// slabs along the longest axis, then cells across the slab, then the previous index (a stable,
// deterministic permutation).
#pragma once
#include "host_grid.hpp"
#include "particles.hpp"
#include "types.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace rolldem {

// perm[new] = old for the n first rows of a host-readable position View; `cell` >= list cutoff.
template <class PositionView>
std::vector<int> spatial_order(const PositionView& x, int n, real cell) {
  real lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], static_cast<real>(x(i, d)));
      hi[d] = std::max(hi[d], static_cast<real>(x(i, d)));
    }
  int a = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[a] - lo[a])
      a = d;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  // Along a: slabs one cell thick. Across: at most ~8 cells per particle
  // in all (a dense pack has fewer than one), so that a sparse or blown-up cloud cannot ask for
  // a huge key table.
  int dims[3];
  const long cap = 8L * n + 64;
  dims[a] = grid_cells(hi[a] - lo[a], cell, std::max(1, n));
  const long across = std::max(1L, cap / dims[a]);
  for (int d : {b, c})
    dims[d] = grid_cells(hi[d] - lo[d], cell, across);
  while (static_cast<long>(dims[b]) * dims[c] > across)
    (dims[b] >= dims[c] ? dims[b] : dims[c]) /= 2;
  auto coord = [&](real v, int d) {
    const real w = (hi[d] - lo[d]) / dims[d];
    return grid_coord(w > 0 ? (v - lo[d]) / w : 0, dims[d]);
  };
  const long n_keys = static_cast<long>(dims[a]) * dims[b] * dims[c];
  std::vector<int> key(n), start(n_keys + 1, 0), perm(n);
  for (int i = 0; i < n; ++i) {
    key[i] = static_cast<int>((static_cast<long>(coord(x(i, a), a)) * dims[b] + coord(x(i, b), b)) *
                                  dims[c] +
                              coord(x(i, c), c));
    ++start[key[i] + 1];
  }
  for (long k = 0; k < n_keys; ++k)
    start[k + 1] += start[k];
  for (int i = 0; i < n; ++i)
    perm[start[key[i]]++] = i; // counting sort: stable in i
  return perm;
}

//! out(k, ...) = in(rows(k), ...) for every k < rows.extent(0): a new View of in's type (any
//! rank 1 to 3, any value type) and label, in kernel `kernel`. Permutes (rows = a permutation)
//! and compacts (rows = the kept indices, ascending) a per-particle View.
template <class View, class RowView, class ExecSpace>
View gather_rows(const View& in, const RowView& rows, ExecSpace space, const char* kernel) {
  static_assert(View::rank >= 1 && View::rank <= 3, "gather_rows: rank 1 to 3");
  const int n = static_cast<int>(rows.extent(0));
  auto layout = in.layout();
  layout.dimension[0] = n;
  View out(Kokkos::view_alloc(std::string(in.label()), Kokkos::WithoutInitializing), layout);
  const int e1 = static_cast<int>(in.extent(1)), e2 = static_cast<int>(in.extent(2));
  Kokkos::parallel_for(
      kernel, Kokkos::RangePolicy<ExecSpace>(space, 0, n), KOKKOS_LAMBDA(const int i) {
        // nvcc: an extended lambda may not first capture a variable inside `if constexpr`.
        (void)out;
        (void)in;
        (void)e1;
        (void)e2;
        const int o = rows(i);
        if constexpr (View::rank == 1) {
          out(i) = in(o);
        } else if constexpr (View::rank == 2) {
          for (int k = 0; k < e1; ++k)
            out(i, k) = in(o, k);
        } else {
          for (int k = 0; k < e1; ++k)
            for (int d = 0; d < e2; ++d)
              out(i, k, d) = in(o, k, d);
        }
      });
  return out;
}

//! v(i, ...) <- v(perm(i), ...) for every row; Views of another extent (e.g. an unused, empty
//! history) are left alone.
template <class View, class PermView, class ExecSpace>
void permute_rows(View& v, const PermView& perm, ExecSpace space) {
  const int n = static_cast<int>(perm.extent(0));
  if (static_cast<int>(v.extent(0)) != n || n == 0)
    return;
  v = gather_rows(v, perm, space, "rolldem::permute_rows");
}

//! Every field of the list gathered by `rows` (gather_rows, one kernel per field): a
//! permutation for the spatial sort, the kept indices for a trim. Fields follow their particle.
template <class Device, class P, class RowView, class ExecSpace>
ParticleViews<Device, P> gather_particles(const ParticleViews<Device, P>& p, const RowView& rows,
                                          ExecSpace space, const char* kernel) {
  ParticleViews<Device, P> out;
  out.n = static_cast<int>(rows.extent(0));
  for_each_particle_field(
      [&](const char*, auto& to, const auto& from) { to = gather_rows(from, rows, space, kernel); },
      out, p);
  return out;
}

} // namespace rolldem
