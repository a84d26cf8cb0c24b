// Half Verlet neighbour list with a skin, and the per-contact history that lives in its slots.
// Each pair is stored once, in the row of its lower index (j > i): the contact law runs once per
// pair and the force kernel adds the reaction to j (force_kernel.hpp says how that stays free of
// races and atomics on CPUs). Rows are sorted by neighbour index, which (1) fixes the order of
// every force sum (Serial == OpenMP bit for bit) and (2) turns the history transfer at a rebuild
// into a merge of two sorted rows.
#pragma once
#include "cell_list.hpp"
#include "slab_colouring.hpp"
#include "types.hpp"

namespace rolldem {

template <class ExecSpace>
class NeighborList {
public:
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using int_view = Kokkos::View<int*, device_type>;
  using row_view = Kokkos::View<int**, device_type>;
  using hist_view = Kokkos::View<real** [3], device_type>;

  struct Buffers {
    row_view neighbors;  // (n, capacity)
    int_view count;      // neighbours in each row
    hist_view shear;     // tangential spring per slot
    hist_view spring;    // EPSD rolling spring moment per slot (extent 0 when not needed)
  };

  Buffers cur, old;
  SlabColouring<ExecSpace> slabs;  // launch order of the force kernel on CPUs (rebuilt here)
  Kokkos::View<real* [3], device_type> x_build;  // positions at the last build
  real skin = 0;
  int capacity = 0;
  long builds = 0;
  bool rolling_history = false;  // allocate/transfer the EPSD spring

  // Rebuild when some particle moved more than half the skin since the last build: then no
  // pair can have come from beyond r_i + r_j + skin into contact.
  template <class PositionView>
  bool needs_rebuild(const PositionView& x, int n, ExecSpace space = ExecSpace()) const {
    if (static_cast<int>(x_build.extent(0)) != n || builds == 0) return true;
    auto xb = x_build;
    real max_d2 = 0;
    Kokkos::parallel_reduce(
        "rolldem::skin_check", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, real& m) {
          const real dx = x(i, 0) - xb(i, 0), dy = x(i, 1) - xb(i, 1), dz = x(i, 2) - xb(i, 2);
          const real d2 = dx * dx + dy * dy + dz * dz;
          m = d2 > m ? d2 : m;
        },
        Kokkos::Max<real>(max_d2));
    return 4 * max_d2 > skin * skin;
  }

  // Builds the list for pairs with |x_i - x_j| < r_i + r_j + skin and carries the history of
  // every pair present before and after over to its new slot.
  template <class PositionView, class RadiusView>
  void build(const PositionView& x, const RadiusView& radius, int n, real r_max,
             ExecSpace space = ExecSpace()) {
    Kokkos::Profiling::pushRegion("rolldem::neighbor_build");
    const bool keep_history = builds > 0 && static_cast<int>(cur.count.extent(0)) == n;
    std::swap(cur, old);
    cells_.build(x, n, 2 * r_max + skin, space);
    if (capacity == 0) capacity = 16;
    if (static_cast<int>(cur.count.extent(0)) != n) cur.count = int_view("nb_count", n);
    for (;;) {
      if (static_cast<int>(cur.neighbors.extent(0)) != n ||
          static_cast<int>(cur.neighbors.extent(1)) != capacity)
        cur.neighbors = row_view("nb_index", n, capacity);
      const int needed = fill(x, radius, n, space);
      if (needed <= capacity) break;
      capacity = needed + needed / 4 + 2;  // grow with headroom, then redo
    }
    allocate_history(cur, n);
    if (keep_history) transfer_history(n, space);
    else {
      Kokkos::deep_copy(space, cur.shear, 0);
      if (rolling_history) Kokkos::deep_copy(space, cur.spring, 0);
    }
    if (static_cast<int>(x_build.extent(0)) != n)
      x_build = Kokkos::View<real* [3], device_type>("x_build", n);
    Kokkos::deep_copy(space, x_build, Kokkos::subview(x, Kokkos::make_pair(0, n), Kokkos::ALL));
    if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible) {
      space.fence();  // the host reads the positions
      slabs.build(x, n, 2 * r_max + skin);
    }
    ++builds;
    Kokkos::Profiling::popRegion();
  }

  // Mean row length (host reduction; for benchmarks and reports).
  double mean_count(ExecSpace space = ExecSpace()) const {
    const int n = static_cast<int>(cur.count.extent(0));
    if (n == 0) return 0;
    auto cnt = cur.count;
    long sum = 0;
    Kokkos::parallel_reduce(
        "rolldem::neighbor_mean", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, long& a) { a += cnt(i); }, sum);
    return static_cast<double>(sum) / n;
  }

  // Forgets all history (e.g. after particles were removed or reordered).
  void invalidate() { builds = 0; }
  // Keeps the history but forces a rebuild at the next check (e.g. the skin changed).
  void invalidate_positions() { Kokkos::deep_copy(x_build, real(1e300)); }

private:
  CellList<ExecSpace> cells_;

  void allocate_history(Buffers& b, int n) {
    if (static_cast<int>(b.shear.extent(0)) != n || static_cast<int>(b.shear.extent(1)) != capacity)
      b.shear = hist_view("nb_shear", n, capacity);
    const int rn = rolling_history ? n : 0;
    const int rc = rolling_history ? capacity : 0;
    if (static_cast<int>(b.spring.extent(0)) != rn || static_cast<int>(b.spring.extent(1)) != rc)
      b.spring = hist_view("nb_spring", rn, rc);
  }

  // Fills sorted rows; returns the largest row length (rows longer than capacity are counted
  // but not stored, so the caller can grow and retry).
  template <class PositionView, class RadiusView>
  int fill(const PositionView& x, const RadiusView& radius, int n, ExecSpace space) {
    auto nb = cur.neighbors;
    auto cnt = cur.count;
    const auto g = cells_.grid;
    auto off = cells_.cell_offset;
    auto parts = cells_.particles;
    const real s = skin;
    const int cap = capacity;
    int max_count = 0;
    Kokkos::parallel_reduce(
        "rolldem::neighbor_fill", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, int& mx) {
          const real xi = x(i, 0), yi = x(i, 1), zi = x(i, 2), ri = radius(i);
          const int cx = g.coord(xi, 0), cy = g.coord(yi, 1), cz = g.coord(zi, 2);
          int c = 0;
          for (int dz = -1; dz <= 1; ++dz) {
            const int z = cz + dz;
            if (z < 0 || z >= g.dims[2]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
              const int y = cy + dy;
              if (y < 0 || y >= g.dims[1]) continue;
              for (int dx = -1; dx <= 1; ++dx) {
                const int xx = cx + dx;
                if (xx < 0 || xx >= g.dims[0]) continue;
                const int cell = g.index(xx, y, z);
                for (int k = off(cell); k < off(cell + 1); ++k) {
                  const int j = parts(k);
                  if (j <= i) continue;  // half list: the pair lives in the lower index's row
                  const real ex = x(j, 0) - xi, ey = x(j, 1) - yi, ez = x(j, 2) - zi;
                  const real cut = ri + radius(j) + s;
                  if (ex * ex + ey * ey + ez * ez < cut * cut) {
                    if (c < cap) {
                      // insertion into the sorted row
                      int p = c;
                      while (p > 0 && nb(i, p - 1) > j) {
                        nb(i, p) = nb(i, p - 1);
                        --p;
                      }
                      nb(i, p) = j;
                    }
                    ++c;
                  }
                }
              }
            }
          }
          cnt(i) = c < cap ? c : cap;
          mx = c > mx ? c : mx;
        },
        Kokkos::Max<int>(max_count));
    return max_count;
  }

  void transfer_history(int n, ExecSpace space) {
    auto nb = cur.neighbors;
    auto cnt = cur.count;
    auto sh = cur.shear;
    auto sp = cur.spring;
    auto onb = old.neighbors;
    auto ocnt = old.count;
    auto osh = old.shear;
    auto osp = old.spring;
    const bool roll = rolling_history && osp.extent(0) == static_cast<size_t>(n);
    Kokkos::parallel_for(
        "rolldem::history_transfer", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          int q = 0;
          const int oc = ocnt(i);
          for (int k = 0; k < cnt(i); ++k) {
            const int j = nb(i, k);
            while (q < oc && onb(i, q) < j) ++q;
            const bool found = q < oc && onb(i, q) == j;
            for (int d = 0; d < 3; ++d) {
              sh(i, k, d) = found ? osh(i, q, d) : real(0);
              if (roll) sp(i, k, d) = found ? osp(i, q, d) : real(0);
            }
          }
        });
  }
};

}  // namespace rolldem
