//! Contact histories keyed by partner global id (docs/mpi.md), MPI-free: what a particle carries
//! when it migrates, and how the histories are re-attached to a list built afresh, whatever the
//! new local indices (as LAMMPS fix_neigh_history keeps `partner` and `valuepartner` per atom).
//!
//! The list keeps a pair's tangential and rolling springs in its slot, seen from the row's
//! particle (kernels/neighbor_list.hpp: the lower local index); from the other particle both
//! change sign. Here every particle gets its own records: one per pair it is in, (partner id,
//! shear, spring) seen from itself, sorted by partner id. A pair's two records are opposite, so
//! either particle alone can give the new slot its history in the new slot's orientation.
#pragma once
#include "neighbor_list.hpp"

#include <Kokkos_Core.hpp>

#include <string>

namespace rolldem {

template <class Device, class H>
struct ParticleHistories {
  using hist_view = Kokkos::View<H* [3], Kokkos::LayoutLeft, Device>;
  int n = 0;                          //!< particles
  Kokkos::View<int*, Device> offset;  //!< (n + 1): particle p's records offset(p) .. offset(p+1)
  Kokkos::View<int*, Device> partner; //!< the other particle's global id, ascending per particle
  hist_view shear;                    //!< tangential spring, seen from the particle
  hist_view spring;                   //!< rolling spring (extent 0 without rolling history)
  int records() const { return n > 0 ? static_cast<int>(partner.extent(0)) : 0; }
};

namespace history_detail {
template <class Device, class H>
void allocate_records(ParticleHistories<Device, H>& h, int total, bool roll) {
  using HV = typename ParticleHistories<Device, H>::hist_view;
  h.partner = Kokkos::View<int*, Device>(
      Kokkos::view_alloc(std::string("hist_partner"), Kokkos::WithoutInitializing), total);
  h.shear = HV(Kokkos::view_alloc(std::string("hist_shear"), Kokkos::WithoutInitializing), total);
  h.spring = HV(Kokkos::view_alloc(std::string("hist_spring"), Kokkos::WithoutInitializing),
                roll ? total : 0);
}

//! offset = exclusive scan of count(0 .. n-1); returns the total.
template <class ExecSpace, class CountFn, class Device>
int scan_offsets(int n, const CountFn& count, const Kokkos::View<int*, Device>& offset,
                 ExecSpace space) {
  int total = 0;
  Kokkos::parallel_scan(
      "rolldem::history_scan", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int p, int& sum, const bool final) {
        if (final)
          offset(p) = sum;
        sum += count(p);
        if (final && p == n - 1)
          offset(n) = sum;
      },
      total);
  if (n == 0)
    Kokkos::deep_copy(space, offset, 0);
  return total;
}
} // namespace history_detail

//! Every particle's records from the list's current slots (after a build, or a step: the
//! histories as they are) and the particles' global ids.
template <class ExecSpace, class P, class IdView>
ParticleHistories<typename NeighborList<ExecSpace, P>::device_type, typename P::force>
extract_histories(const NeighborList<ExecSpace, P>& list, const IdView& id, int n,
                  ExecSpace space = ExecSpace()) {
  using H = typename P::force;
  using Device = typename NeighborList<ExecSpace, P>::device_type;
  ParticleHistories<Device, H> h;
  h.n = n;
  h.offset = Kokkos::View<int*, Device>("hist_offset", n + 1);
  const auto c = list.cur;
  const auto col_offset = list.index.col_offset, col_slot = list.index.col_slot,
             owner = list.index.owner;
  const bool roll = list.rolling_history && c.spring.extent(0) == c.neighbors.extent(0);
  const int total = history_detail::scan_offsets(
      n, KOKKOS_LAMBDA(const int p) { return c.count(p) + col_offset(p + 1) - col_offset(p); },
      h.offset, space);
  history_detail::allocate_records(h, total, roll);
  const auto off = h.offset, partner = h.partner;
  const auto shear = h.shear, spring = h.spring;
  Kokkos::parallel_for(
      "rolldem::history_extract", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int p) {
        int r = off(p);
        auto put = [&](const int s, const int other, const H sign) {
          partner(r) = id(other);
          for (int d = 0; d < 3; ++d) {
            shear(r, d) = sign * c.shear(s, d);
            if (roll)
              spring(r, d) = sign * c.spring(s, d);
          }
          ++r;
        };
        for (int s = c.offset(p); s < c.offset(p) + c.count(p); ++s)
          put(s, c.neighbors(s), H(1)); // p's row: seen from p
        for (int k = col_offset(p); k < col_offset(p + 1); ++k)
          put(col_slot(k), owner(col_slot(k)), H(-1)); // p's column: seen from the row
        // Insertion sort by partner id (a particle has a few dozen records at most).
        for (int a = off(p) + 1; a < off(p + 1); ++a)
          for (int b = a; b > off(p) && partner(b - 1) > partner(b); --b) {
            const int t = partner(b);
            partner(b) = partner(b - 1);
            partner(b - 1) = t;
            for (int d = 0; d < 3; ++d) {
              const H u = shear(b, d);
              shear(b, d) = shear(b - 1, d);
              shear(b - 1, d) = u;
              if (roll) {
                const H w = spring(b, d);
                spring(b, d) = spring(b - 1, d);
                spring(b - 1, d) = w;
              }
            }
          }
      });
  space.fence();
  return h;
}

//! The records of particles rows(0 .. m-1), in that order: after a reordering, or the particles
//! that stay at a migration.
template <class ExecSpace, class Device, class H, class RowView>
ParticleHistories<Device, H> gather_histories(const ParticleHistories<Device, H>& h,
                                              const RowView& rows, ExecSpace space = ExecSpace()) {
  ParticleHistories<Device, H> out;
  const int m = static_cast<int>(rows.extent(0));
  out.n = m;
  out.offset = Kokkos::View<int*, Device>("hist_offset", m + 1);
  const auto in_off = h.offset;
  const int total = history_detail::scan_offsets(
      m, KOKKOS_LAMBDA(const int q) { return in_off(rows(q) + 1) - in_off(rows(q)); }, out.offset,
      space);
  const bool roll = h.spring.extent(0) == h.partner.extent(0) && h.partner.extent(0) > 0;
  history_detail::allocate_records(out, total, roll);
  const auto off = out.offset;
  const auto partner = out.partner, in_partner = h.partner;
  const auto shear = out.shear, spring = out.spring, in_shear = h.shear, in_spring = h.spring;
  Kokkos::parallel_for(
      "rolldem::history_gather", Kokkos::RangePolicy<ExecSpace>(space, 0, m),
      KOKKOS_LAMBDA(const int q) {
        const int from = in_off(rows(q));
        for (int k = 0; k < off(q + 1) - off(q); ++k) {
          partner(off(q) + k) = in_partner(from + k);
          for (int d = 0; d < 3; ++d) {
            shear(off(q) + k, d) = in_shear(from + k, d);
            if (roll)
              spring(off(q) + k, d) = in_spring(from + k, d);
          }
        }
      });
  space.fence();
  return out;
}

//! The histories of a list just built over particles with global ids `id` and records `h` (one
//! per particle, same order): slot (i, j) gets i's record of partner id(j), seen from i as the
//! slot is, or zero for a pair without one (a new contact).
template <class ExecSpace, class P, class IdView, class Device>
void attach_histories(NeighborList<ExecSpace, P>& list, const IdView& id, int n,
                      const ParticleHistories<Device, typename P::force>& h,
                      ExecSpace space = ExecSpace()) {
  using H = typename P::force;
  const auto c = list.cur;
  const bool roll = list.rolling_history && c.spring.extent(0) == c.neighbors.extent(0);
  const bool have_spring = h.spring.extent(0) == h.partner.extent(0) && h.partner.extent(0) > 0;
  const auto off = h.offset, partner = h.partner;
  const auto shear = h.shear, spring = h.spring;
  Kokkos::parallel_for(
      "rolldem::history_attach", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int i) {
        const int end = off(i + 1);
        for (int s = c.offset(i); s < c.offset(i) + c.count(i); ++s) {
          const int want = id(c.neighbors(s));
          int lo = off(i), hi = end; // binary search among i's records
          while (lo < hi) {
            const int mid = (lo + hi) / 2;
            if (partner(mid) < want)
              lo = mid + 1;
            else
              hi = mid;
          }
          const bool found = lo < end && partner(lo) == want;
          for (int d = 0; d < 3; ++d) {
            c.shear(s, d) = found ? shear(lo, d) : H(0);
            if (roll)
              c.spring(s, d) = found && have_spring ? spring(lo, d) : H(0);
          }
        }
      });
  space.fence();
}

} // namespace rolldem
