// Periodic spatial sorting of the particles for cache locality: neighbours in space become
// neighbours in memory, so the force kernel's loads of x_j, v_j, ... hit the cache. The order is
// the force kernel's launch order (slabs along the longest axis, see slab_colouring.hpp), then
// cells across the slab, then the previous index (a stable, deterministic permutation).
#pragma once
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
      lo[d] = std::min(lo[d], x(i, d));
      hi[d] = std::max(hi[d], x(i, d));
    }
  int a = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[a] - lo[a]) a = d;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  int dims[3];
  for (int d = 0; d < 3; ++d)
    dims[d] = n > 0 ? std::max(1, static_cast<int>(std::floor((hi[d] - lo[d]) / cell))) : 1;
  auto coord = [&](real v, int d) {
    const real w = (hi[d] - lo[d]) / dims[d];
    const int k = w > 0 ? static_cast<int>((v - lo[d]) / w) : 0;
    return std::min(dims[d] - 1, std::max(0, k));
  };
  const long n_keys = static_cast<long>(dims[a]) * dims[b] * dims[c];
  std::vector<int> key(n), start(n_keys + 1, 0), perm(n);
  for (int i = 0; i < n; ++i) {
    key[i] = static_cast<int>((static_cast<long>(coord(x(i, a), a)) * dims[b] + coord(x(i, b), b)) *
                                  dims[c] + coord(x(i, c), c));
    ++start[key[i] + 1];
  }
  for (long k = 0; k < n_keys; ++k) start[k + 1] += start[k];
  for (int i = 0; i < n; ++i) perm[start[key[i]]++] = i;  // counting sort: stable in i
  return perm;
}

// v(i, ...) <- v(perm(i), ...) for every row (rank 1 to 3); Views of another extent (e.g. an
// unused, empty history) are left alone.
template <class View, class PermView, class ExecSpace>
void permute_rows(View& v, const PermView& perm, ExecSpace space) {
  const int n = static_cast<int>(perm.extent(0));
  if (static_cast<int>(v.extent(0)) != n || n == 0) return;
  View out(Kokkos::view_alloc(std::string(v.label()), Kokkos::WithoutInitializing), v.layout());
  const View in = v;
  const int e1 = static_cast<int>(v.extent(1)), e2 = static_cast<int>(v.extent(2));
  Kokkos::parallel_for(
      "rolldem::permute_rows", Kokkos::RangePolicy<ExecSpace>(space, 0, n), KOKKOS_LAMBDA(const int i) {
        const int o = perm(i);
        if constexpr (View::rank == 1) {
          out(i) = in(o);
        } else if constexpr (View::rank == 2) {
          for (int k = 0; k < e1; ++k) out(i, k) = in(o, k);
        } else {
          for (int k = 0; k < e1; ++k)
            for (int d = 0; d < e2; ++d) out(i, k, d) = in(o, k, d);
        }
      });
  v = out;
}

}  // namespace rolldem
