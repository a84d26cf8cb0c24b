//! The ghost-exchange plan of one rank (docs/mpi.md), MPI-free so it is tested in one process:
//! which of its particles each adjacent sub-domain needs as ghosts, and the Kokkos kernels that
//! pack those rows from device Views into a send buffer and unpack a received buffer into ghost
//! rows. The plan is made at every neighbour-list build (after the migration, so every particle
//! is inside its owner's sub-domain) and reused, unchanged, by every step until the next build.
//!
//! Rule: particle i is sent to neighbour B when its centre is within the interaction range
//! (2 r_max + skin) of B's sub-domain. That is enough: a pair (i, j) of the list has
//! |x_i - x_j| < r_i + r_j + skin <= range, and x_j lies in B, so i is within range of B. And it
//! only ever concerns the adjacent sub-domains, since none is thinner than the range
//! (Decomposition::make checks it).
#pragma once
#include "parallel/decomposition.hpp"

#include <Kokkos_Core.hpp>

#include <vector>

namespace rolldem::parallel {

//! The rows one rank sends: to neighbors[k] the local rows index(offset[k] .. offset[k+1]),
//! ascending (so the receiver's ghost order is the sender's memory order, fixed until the next
//! build).
template <class Device>
struct GhostPlan {
  std::vector<int> neighbors; //!< adjacent ranks, ascending (Decomposition::neighbors)
  std::vector<int> offset;    //!< neighbors.size() + 1 entries
  Kokkos::View<int*, Device> index;

  int count(std::size_t k) const { return offset[k + 1] - offset[k]; }
  int total() const { return offset.empty() ? 0 : offset.back(); }
  //! The local rows sent to neighbors[k].
  Kokkos::View<int*, Device> rows_for(std::size_t k) const {
    return Kokkos::subview(index, Kokkos::make_pair(offset[k], offset[k + 1]));
  }
};

namespace detail {
//! A sub-domain in a form a kernel captures by value.
struct Box {
  double lo[3], hi[3];
  double period[3] = {0, 0, 0}; // periodic length along an axis (0: not periodic)
  KOKKOS_INLINE_FUNCTION double distance2(const double x, const double y, const double z) const {
    const double p[3] = {x, y, z};
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      double d = gap(p[a], a);
      if (period[a] > 0) { // the nearest image of the point (the first and last slabs meet)
        const double below = gap(p[a] - period[a], a), above = gap(p[a] + period[a], a);
        d = below < d ? below : d;
        d = above < d ? above : d;
      }
      d2 += d * d;
    }
    return d2;
  }
  KOKKOS_INLINE_FUNCTION double gap(const double v, const int a) const {
    return v < lo[a] ? lo[a] - v : (v > hi[a] ? v - hi[a] : 0.0);
  }
};
} // namespace detail

//! The plan of `rank` for its n particles at positions x (rows 0 .. n-1, a View of [3]):
//! per neighbour, count (reduce) then fill in ascending row order (scan).
template <class ExecSpace, class XView>
GhostPlan<typename XView::device_type> make_ghost_plan(const Decomposition& d, int rank,
                                                       const XView& x, int n,
                                                       ExecSpace space = ExecSpace()) {
  using Device = typename XView::device_type;
  GhostPlan<Device> plan;
  plan.neighbors = d.neighbors(rank);
  const double range2 = d.range() * d.range();
  std::vector<detail::Box> boxes;
  for (int r : plan.neighbors) {
    const SubDomain s = d.periodic_bounds(r);
    boxes.push_back({{s.lo[0], s.lo[1], s.lo[2]},
                     {s.hi[0], s.hi[1], s.hi[2]},
                     {d.period(0), d.period(1), d.period(2)}});
  }
  plan.offset.assign(plan.neighbors.size() + 1, 0);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const detail::Box b = boxes[k];
    int c = 0;
    Kokkos::parallel_reduce(
        "rolldem::ghost_count", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, int& sum) {
          sum += b.distance2(x(i, 0), x(i, 1), x(i, 2)) < range2 ? 1 : 0;
        },
        c);
    plan.offset[k + 1] = plan.offset[k] + c;
  }
  plan.index = Kokkos::View<int*, Device>(
      Kokkos::view_alloc(std::string("ghost_send_index"), Kokkos::WithoutInitializing),
      plan.total());
  const auto index = plan.index;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const detail::Box b = boxes[k];
    const int first = plan.offset[k];
    Kokkos::parallel_scan(
        "rolldem::ghost_fill", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, int& pos, const bool final) {
          const bool send = b.distance2(x(i, 0), x(i, 1), x(i, 2)) < range2;
          if (final && send)
            index(first + pos) = i;
          pos += send ? 1 : 0;
        });
  }
  space.fence();
  return plan;
}

//! buffer(m, c) = rows(index(m), c0 + c) for m < index.extent(0), c < buffer.extent(1): the rows
//! a neighbour gets, contiguous (a LayoutRight buffer is one message).
template <class ExecSpace, class RowView, class IndexView, class BufferView>
void pack_rows(const RowView& rows, const IndexView& index, const BufferView& buffer, int c0 = 0,
               ExecSpace space = ExecSpace()) {
  const int width = static_cast<int>(buffer.extent(1));
  Kokkos::parallel_for(
      "rolldem::ghost_pack",
      Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(index.extent(0))),
      KOKKOS_LAMBDA(const int m) {
        const int i = index(m);
        for (int c = 0; c < width; ++c)
          buffer(m, c) = rows(i, c0 + c);
      });
}

//! rows(first + m, c0 + c) = buffer(m, c): a received buffer into ghost rows first .. first +
//! buffer.extent(0) - 1.
template <class ExecSpace, class BufferView, class RowView>
void unpack_rows(const BufferView& buffer, const RowView& rows, int first, int c0 = 0,
                 ExecSpace space = ExecSpace()) {
  const int width = static_cast<int>(buffer.extent(1));
  Kokkos::parallel_for(
      "rolldem::ghost_unpack",
      Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(buffer.extent(0))),
      KOKKOS_LAMBDA(const int m) {
        for (int c = 0; c < width; ++c)
          rows(first + m, c0 + c) = buffer(m, c);
      });
}

} // namespace rolldem::parallel
