// Half Verlet neighbour list with a skin, and the per-contact history that lives in its slots.
// Each pair is stored once, in the row of its lower index (j > i): the contact law runs once per
// pair; each particle gathers its slots' results through the ContactIndex built here
// (contact_index.hpp), so no force is scattered. Rows are sorted by neighbour index, which (1)
// fixes the order of every force sum (Serial == OpenMP bit for bit) and (2) turns the history
// transfer at a rebuild into a merge of two sorted rows (or, after a spatial sort, a binary
// search in the old row).
#pragma once
#include "cell_list.hpp"
#include "contact_index.hpp"
#include "periodic_box.hpp"
#include "precision.hpp"
#include "types.hpp"

#include <stdexcept>
#include <string>

namespace rolldem {

//! P: the precision; positions in its state scalar, histories in its force scalar.
template <class ExecSpace, class P = DoublePrecision>
class NeighborList {
public:
  using S = typename P::state;
  using H = typename P::force;
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using int_view = Kokkos::View<int*, device_type>;
  // Histories per slot, each component contiguous: the pair launch's SIMD lanes load and
  // store whole vectors of consecutive slots.
  using hist_view = Kokkos::View<H* [3], Kokkos::LayoutLeft, device_type>;

  // Compressed rows (CSR): row i is neighbors(offset(i) .. offset(i) + count(i)); a slot's
  // history lives at the same position. No padding: the force kernel streams only used slots.
  struct Buffers {
    int_view offset;    // (n + 1) start of each row
    int_view count;     // (n) neighbours in each row
    int_view neighbors; // (capacity) neighbour indices, row after row
    hist_view shear;    // (capacity) tangential spring per slot
    hist_view
        spring; // (capacity) rolling spring moment (CDT, EPSD) per slot (extent 0 when unused)
    // (capacity) the partner's periodic image per slot (PeriodicBox::code); extent 0 when no
    // axis is periodic, so walled scenes carry no image traffic.
    Kokkos::View<unsigned char*, device_type> image;
  };

  Buffers cur, old;
  ContactIndex<ExecSpace> index;             // slot owners and columns of cur (rebuilt with it)
  Kokkos::View<S* [3], device_type> x_build; // positions at the last build
  real skin = 0;
  int capacity = 0; // slots allocated in cur (>= pairs)
  int pairs = 0;    // slots in use
  long builds = 0;
  bool rolling_history = false; // allocate/transfer the rolling spring (CDT, EPSD)
  PeriodicBox box;              // periodic axes: pairs across their faces get image codes
  // Fixed particles have inverse mass 0: with this View set (the particles' inverse masses), a
  // pair of two fixed particles gets no slot (they exert nothing on each other). Empty: none.
  Kokkos::View<const S*, Kokkos::LayoutStride, device_type> fixed_test;

  // The rows of one sub-domain of several (sub_domain_link.hpp): rows from `owned` on are
  // ghosts. A pair of an owned and a ghost row lives in the row of the lower key (global id), so
  // the two ranks holding it evaluate it in one orientation, with the same bits; two ghosts make
  // no pair (their owners hold it). Pairs of two owned rows keep the lower index's row, so a
  // particle's column still holds only lower owned rows (the blocked launch relies on it) and
  // ghost rows (evaluated before it). owned < 0: every row is owned (one rank: no keys read).
  struct Keys {
    Kokkos::View<const int*, device_type> key;
    int owned = -1;
  };

  // Rebuild when some particle moved more than half the skin since the last build: then no
  // pair can have come from beyond r_i + r_j + skin into contact.
  template <class PositionView>
  bool needs_rebuild(const PositionView& x, int n, ExecSpace space = ExecSpace()) const {
    if (static_cast<int>(x_build.extent(0)) != n || builds == 0)
      return true;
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
  // every pair present before and after over to its new slot: count -> scan -> fill. With keys
  // (a sub-domain's rows), the histories start at zero: the link attaches them by global id.
  template <class PositionView, class RadiusView>
  void build(const PositionView& x, const RadiusView& radius, int n, real r_max,
             ExecSpace space = ExecSpace(), const Keys& keys = Keys()) {
    Kokkos::Profiling::pushRegion("rolldem::neighbor_build");
    const bool keyed = keys.owned >= 0;
    const bool keep_history = !keyed && builds > 0 && static_cast<int>(cur.count.extent(0)) == n;
    std::swap(cur, old);
    if (box.any())
      check_periodic_length(r_max);
    cells_.build(x, n, 2 * r_max + skin, space, box);
    if (static_cast<int>(cur.count.extent(0)) != n) {
      cur.count = int_view("nb_count", n);
      cur.offset = int_view("nb_offset", n + 1);
    }
    if (keyed)
      visit_pairs<false, true>(x, radius, n, space, keys); // counts
    else
      visit_pairs<false, false>(x, radius, n, space, keys);
    auto cnt = cur.count;
    auto off = cur.offset;
    int total = 0;
    Kokkos::parallel_scan(
        "rolldem::neighbor_scan", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, int& sum, const bool final) {
          if (final)
            off(i) = sum;
          sum += cnt(i);
          if (final && i == n - 1)
            off(n) = sum;
        },
        total);
    if (n == 0)
      Kokkos::deep_copy(space, off, 0);
    pairs = total;
    if (static_cast<int>(cur.neighbors.extent(0)) < total) {
      capacity = total + total / 8 + 16; // headroom: rebuilds seldom reallocate
      cur.neighbors =
          int_view(Kokkos::view_alloc("nb_index", Kokkos::WithoutInitializing), capacity);
    }
    capacity = static_cast<int>(cur.neighbors.extent(0));
    const int image_slots = box.any() ? capacity : 0;
    if (static_cast<int>(cur.image.extent(0)) != image_slots)
      cur.image = decltype(cur.image)(Kokkos::view_alloc("nb_image", Kokkos::WithoutInitializing),
                                      image_slots);
    if (keyed)
      visit_pairs<true, true>(x, radius, n, space, keys); // sorted rows
    else
      visit_pairs<true, false>(x, radius, n, space, keys);
    allocate_history(cur);
    if (keep_history && permuted_)
      transfer_history_permuted(n, space);
    else if (keep_history)
      transfer_history(n, space);
    else {
      Kokkos::deep_copy(space, cur.shear, 0);
      if (rolling_history)
        Kokkos::deep_copy(space, cur.spring, 0);
    }
    const int moving = keyed ? keys.owned : n; // the rows the skin check follows (not ghosts)
    if (static_cast<int>(x_build.extent(0)) != moving)
      x_build = Kokkos::View<S* [3], device_type>("x_build", moving);
    Kokkos::deep_copy(space, x_build,
                      Kokkos::subview(x, Kokkos::make_pair(0, moving), Kokkos::ALL));
    build_index(n, space, keyed ? keys.owned : n);
    ++builds;
    permuted_ = false;
    Kokkos::Profiling::popRegion();
  }

  // The particles were reordered (perm[new] = old) since the last build: the next build finds
  // each pair's history under the old indices.
  void set_permutation(const int_view& perm) {
    prev_index_ = perm;
    permuted_ = true;
  }

  // Mean row length (host reduction; for benchmarks and reports).
  double mean_count(ExecSpace space = ExecSpace()) const {
    (void)space;
    const int n = static_cast<int>(cur.count.extent(0));
    return n > 0 ? static_cast<double>(pairs) / n : 0.0;
  }

  // The contact index of cur (after a build, or after cur was read from a checkpoint); `summed`:
  // the rows the particle launch sums (the owned ones).
  void build_index(int n, ExecSpace space = ExecSpace(), int summed = -1) {
    index.build(cur.offset, cur.count, cur.neighbors, n, pairs, space, summed < 0 ? n : summed);
  }

  // The first slot of rows `owned` .. (the ghost rows): pairs when every row is owned. One
  // value read back, at a build.
  int first_slot_of_row(int owned, ExecSpace space = ExecSpace()) const {
    if (owned >= static_cast<int>(cur.count.extent(0)))
      return pairs;
    int first = 0;
    Kokkos::deep_copy(space, first, Kokkos::subview(cur.offset, owned));
    space.fence();
    return first;
  }

  // The minimum image is unique only if a periodic length is at least twice the longest cutoff
  // 2 r_max + skin (the scene refuses shorter boxes; a stage's larger skin is caught here).
  void check_periodic_length(real r_max) const {
    for (int d = 0; d < 3; ++d)
      if (box.along(d) && box.length[d] < 2 * (2 * r_max + skin))
        throw std::runtime_error(
            "neighbour list: the periodic length along " + std::string(1, "xyz"[d]) + " (" +
            std::to_string(box.length[d]) + " m) is below 2 x (d_max + skin) = " +
            std::to_string(2 * (2 * r_max + skin)) + " m: a pair would meet two images");
  }

  // Forgets all history (e.g. after particles were removed or reordered).
  void invalidate() { builds = 0; }
  // Keeps the history but forces a rebuild at the next check (e.g. the skin changed).
  void invalidate_positions() { Kokkos::deep_copy(x_build, S(1e30)); } // within float range

private:
  CellList<ExecSpace> cells_;
  int_view prev_index_;
  bool permuted_ = false;

public: // the launches below: nvcc refuses a KOKKOS_LAMBDA in a private member function
  void allocate_history(Buffers& b) {
    const int cap = static_cast<int>(b.neighbors.extent(0));
    if (static_cast<int>(b.shear.extent(0)) != cap)
      b.shear = hist_view("nb_shear", cap);
    const int rc = rolling_history ? cap : 0;
    if (static_cast<int>(b.spring.extent(0)) != rc)
      b.spring = hist_view("nb_spring", rc);
  }

  // Fill = false: counts each row's pairs. Fill = true: writes each row, sorted by neighbour
  // index (insertion into the row), at its offset. Keyed: the rule of Keys for ghost rows.
  template <bool Fill, bool Keyed, class PositionView, class RadiusView>
  void visit_pairs(const PositionView& x, const RadiusView& radius, int n, ExecSpace space,
                   const Keys& keys) {
    auto nb = cur.neighbors;
    auto img = cur.image;
    const auto im = fixed_test;
    const bool any_fixed = fixed_test.extent(0) > 0;
    const PeriodicBox pb = box;
    const bool periodic = box.any();
    auto cnt = cur.count;
    auto row = cur.offset;
    const auto g = cells_.grid;
    auto off = cells_.cell_offset;
    auto parts = cells_.particles;
    const real s = skin;
    const auto key = keys.key;
    const int owned = keys.owned;
    Kokkos::parallel_for(
        Fill ? "rolldem::neighbor_fill" : "rolldem::neighbor_count",
        Kokkos::RangePolicy<ExecSpace>(space, 0, n), KOKKOS_LAMBDA(const int i) {
          // nvcc: an extended lambda may not first capture a variable inside `if constexpr`.
          (void)nb;
          (void)img;
          (void)im;
          (void)cnt;
          (void)key;
          (void)owned;
          const real xi = x(i, 0), yi = x(i, 1), zi = x(i, 2), ri = radius(i);
          const int cx = g.coord(xi, 0), cy = g.coord(yi, 1), cz = g.coord(zi, 2);
          const int base = Fill ? row(i) : 0;
          int c = 0;
          // Along a periodic axis the stencil wraps: a cell beyond a face is the one at the far
          // face, its particles shifted by one length (w: that shift). The unwrapped cell
          // indices cz + dz are distinct, so no (partner, image) is visited twice, even with one
          // or two cells along the axis.
          for (int dz = -1; dz <= 1; ++dz) {
            int z = cz + dz, wz = 0;
            if (!wrap(z, wz, g.dims[2], pb.along(2)))
              continue;
            for (int dy = -1; dy <= 1; ++dy) {
              int y = cy + dy, wy = 0;
              if (!wrap(y, wy, g.dims[1], pb.along(1)))
                continue;
              for (int dx = -1; dx <= 1; ++dx) {
                int xx = cx + dx, wx = 0;
                if (!wrap(xx, wx, g.dims[0], pb.along(0)))
                  continue;
                const int cell = g.index(xx, y, z);
                const unsigned char code = PeriodicBox::code(wx, wy, wz);
                const Vec3T<S> sh = periodic ? pb.shift<S>(code) : Vec3T<S>{S(0), S(0), S(0)};
                for (int k = off(cell); k < off(cell + 1); ++k) {
                  const int j = parts(k);
                  if constexpr (Keyed) {
                    const bool ghost_i = i >= owned, ghost_j = j >= owned;
                    if (ghost_i && ghost_j)
                      continue; // their owners hold the pair
                    if (ghost_i != ghost_j ? key(j) <= key(i) : j <= i)
                      continue; // across ranks: the lower key's row; else the lower index's
                  } else if (j <= i) {
                    continue; // half list: the pair lives in the lower index's row
                  }
                  if (any_fixed && im(i) == 0 && im(j) == 0)
                    continue; // two fixed particles: nothing to evaluate
                  // As the pair launch sees the partner: (x_j + shift) - x_i.
                  const real ex = (x(j, 0) + sh.x) - xi, ey = (x(j, 1) + sh.y) - yi,
                             ez = (x(j, 2) + sh.z) - zi;
                  const real cut = ri + radius(j) + s;
                  if (ex * ex + ey * ey + ez * ez < cut * cut) {
                    if constexpr (Fill) {
                      int p = c;
                      while (p > 0 && nb(base + p - 1) > j) {
                        nb(base + p) = nb(base + p - 1);
                        if (periodic)
                          img(base + p) = img(base + p - 1);
                        --p;
                      }
                      nb(base + p) = j;
                      if (periodic)
                        img(base + p) = code;
                    }
                    ++c;
                  }
                }
              }
            }
          }
          if constexpr (!Fill)
            cnt(i) = c;
        });
  }

  // Cell index c of an axis with `dims` cells: false if beyond a wall-bounded edge; along a
  // periodic axis wrapped into range, with the partner's shift in w.
  KOKKOS_INLINE_FUNCTION static bool wrap(int& c, int& w, const int dims, const bool periodic) {
    if (c >= 0 && c < dims)
      return true;
    if (!periodic)
      return false;
    w = c < 0 ? -1 : 1;
    c -= w * dims;
    return true;
  }

  // After a reordering: pair (i, j) was pair (perm i, perm j), stored in the row of the smaller
  // old index; if that was j's, the history was seen from the other body and changes sign.
  void transfer_history_permuted(int n, ExecSpace space) {
    const Buffers c = cur, o = old;
    auto perm = prev_index_;
    const bool roll = rolling_history && o.spring.extent(0) == o.neighbors.extent(0);
    Kokkos::parallel_for(
        "rolldem::history_transfer_permuted", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          const int oi = perm(i);
          for (int s = c.offset(i); s < c.offset(i) + c.count(i); ++s) {
            const int oj = perm(c.neighbors(s));
            const int owner = oi < oj ? oi : oj, other = oi < oj ? oj : oi;
            const H sign = oi < oj ? H(1) : H(-1);
            const int end = o.offset(owner) + o.count(owner);
            int lo = o.offset(owner), hi = end; // binary search in the sorted old row
            while (lo < hi) {
              const int mid = (lo + hi) / 2;
              if (o.neighbors(mid) < other)
                lo = mid + 1;
              else
                hi = mid;
            }
            const bool found = lo < end && o.neighbors(lo) == other;
            for (int d = 0; d < 3; ++d) {
              c.shear(s, d) = found ? sign * o.shear(lo, d) : H(0);
              if (roll)
                c.spring(s, d) = found ? sign * o.spring(lo, d) : H(0);
            }
          }
        });
  }

  // Same indices: merge of the old and the new sorted row.
  void transfer_history(int n, ExecSpace space) {
    const Buffers c = cur, o = old;
    const bool roll = rolling_history && o.spring.extent(0) == o.neighbors.extent(0);
    Kokkos::parallel_for(
        "rolldem::history_transfer", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          int q = o.offset(i);
          const int oe = q + o.count(i);
          for (int s = c.offset(i); s < c.offset(i) + c.count(i); ++s) {
            const int j = c.neighbors(s);
            while (q < oe && o.neighbors(q) < j)
              ++q;
            const bool found = q < oe && o.neighbors(q) == j;
            for (int d = 0; d < 3; ++d) {
              c.shear(s, d) = found ? o.shear(q, d) : H(0);
              if (roll)
                c.spring(s, d) = found ? o.spring(q, d) : H(0);
            }
          }
        });
  }
};

} // namespace rolldem
