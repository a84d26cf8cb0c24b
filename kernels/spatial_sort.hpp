// Periodic spatial sorting of the particles for cache locality: neighbours in space become
// neighbours in memory, so the pair launch's loads of x_j, v_j, ... hit the cache. The order is
// slabs along the longest axis, then cells across the slab, then the previous index (a stable,
// deterministic permutation).
#pragma once
#include "host_grid.hpp"
#include "particles.hpp"
#include "types.hpp"

#include <Kokkos_Sort.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace rolldem {

// The sort's grid: slabs one cell thick along the longest axis a, cells across them (b, c).
// Made on the host from the positions' bounds; its key() is the same arithmetic on every
// backend, so the host and the device order agree.
struct SortGrid {
  int a = 0, b = 1, c = 2;
  int dims[3] = {1, 1, 1};
  real lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};

  // lo/hi: the bounds of the finite coordinates (NaN ignored), each clamped into +-1e300.
  static SortGrid make(const real (&lo)[3], const real (&hi)[3], int n, real cell) {
    SortGrid g;
    for (int d = 0; d < 3; ++d) {
      g.lo[d] = lo[d];
      g.hi[d] = hi[d];
    }
    for (int d = 1; d < 3; ++d)
      if (hi[d] - lo[d] > hi[g.a] - lo[g.a])
        g.a = d;
    g.b = (g.a + 1) % 3;
    g.c = (g.a + 2) % 3;
    // Along a: slabs one cell thick. Across: at most ~8 cells per particle
    // in all (a dense pack has fewer than one), so that a sparse or blown-up cloud cannot ask for
    // a huge key table.
    const long cap = 8L * n + 64;
    g.dims[g.a] = grid_cells(hi[g.a] - lo[g.a], cell, std::max(1, n));
    const long across = std::max(1L, cap / g.dims[g.a]);
    for (int d : {g.b, g.c})
      g.dims[d] = grid_cells(hi[d] - lo[d], cell, across);
    while (static_cast<long>(g.dims[g.b]) * g.dims[g.c] > across)
      (g.dims[g.b] >= g.dims[g.c] ? g.dims[g.b] : g.dims[g.c]) /= 2;
    return g;
  }
  long keys() const { return static_cast<long>(dims[a]) * dims[b] * dims[c]; }
  KOKKOS_INLINE_FUNCTION int coord(real v, int d) const {
    const real w = (hi[d] - lo[d]) / dims[d];
    return grid_coord(w > 0 ? (v - lo[d]) / w : 0, dims[d]);
  }
  // The cell of (x0, x1, x2), slab-major: [0, keys()).
  KOKKOS_INLINE_FUNCTION int key(real x0, real x1, real x2) const {
    const real v[3] = {x0, x1, x2};
    return static_cast<int>(
        (static_cast<long>(coord(v[a], a)) * dims[b] + coord(v[b], b)) * dims[c] + coord(v[c], c));
  }
};

// perm[new] = old for the n first rows of a host-readable position View; `cell` >= list cutoff.
// The order: by cell key, then by the previous index (a stable counting sort).
template <class PositionView>
std::vector<int> spatial_order(const PositionView& x, int n, real cell) {
  real lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], static_cast<real>(x(i, d)));
      hi[d] = std::max(hi[d], static_cast<real>(x(i, d)));
    }
  const SortGrid g = SortGrid::make(lo, hi, n, cell);
  const long n_keys = g.keys();
  std::vector<int> key(n), start(n_keys + 1, 0), perm(n);
  for (int i = 0; i < n; ++i) {
    key[i] = g.key(x(i, 0), x(i, 1), x(i, 2));
    ++start[key[i] + 1];
  }
  for (long k = 0; k < n_keys; ++k)
    start[k + 1] += start[k];
  for (int i = 0; i < n; ++i)
    perm[start[key[i]]++] = i; // counting sort: stable in i
  return perm;
}

// The same order computed in `space` (device backends: no host round trip but the bounds'
// six numbers): the bounds by reductions, each particle's key (cell, previous index) as one
// 64-bit number, sorted by Kokkos::sort; keys are distinct, so the order is deterministic and
// equals spatial_order's.
template <class PositionView, class ExecSpace>
Kokkos::View<int*, typename ExecSpace::memory_space> spatial_order_in(const PositionView& x, int n,
                                                                      real cell, ExecSpace space) {
  using Space = typename ExecSpace::memory_space;
  real lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    real mn, mx;
    Kokkos::parallel_reduce(
        "rolldem::sort_bounds", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, real& m) {
          const real v = x(i, d);
          if (v < m)
            m = v;
        },
        Kokkos::Min<real>(mn));
    Kokkos::parallel_reduce(
        "rolldem::sort_bounds", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, real& m) {
          const real v = x(i, d);
          if (v > m)
            m = v;
        },
        Kokkos::Max<real>(mx));
    lo[d] = std::min(real(1e300), mn); // as the host loop, which starts from +-1e300
    hi[d] = std::max(real(-1e300), mx);
  }
  const SortGrid g = SortGrid::make(lo, hi, n, cell);
  Kokkos::View<long long*, Space> keys(Kokkos::view_alloc("sort_keys", Kokkos::WithoutInitializing),
                                       n);
  const long long nn = n;
  Kokkos::parallel_for(
      "rolldem::sort_keys", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int i) {
        keys(i) = static_cast<long long>(g.key(x(i, 0), x(i, 1), x(i, 2))) * nn + i;
      });
  Kokkos::sort(keys);
  Kokkos::View<int*, Space> perm(Kokkos::view_alloc("sort_perm", Kokkos::WithoutInitializing), n);
  Kokkos::parallel_for(
      "rolldem::sort_perm", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int i) { perm(i) = static_cast<int>(keys(i) % nn); });
  return perm;
}

// How many rows a permutation moves (perm(i) != i), reduced in `space`.
template <class PermView, class ExecSpace>
int moved_rows(const PermView& perm, ExecSpace space) {
  int moved = 0;
  Kokkos::parallel_reduce(
      "rolldem::sort_moved", Kokkos::RangePolicy<ExecSpace>(space, 0, perm.extent(0)),
      KOKKOS_LAMBDA(const int i, int& m) { m += perm(i) != i; }, moved);
  return moved;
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
