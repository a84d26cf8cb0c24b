//! Migration at a neighbour-list build (docs/mpi.md), MPI-free so it is tested in one process:
//! which particles left a rank's sub-domain and for which adjacent rank, every field of the
//! particle field list (ROLLDEM_PARTICLE_FIELDS, kernels/particles.hpp) packed into one row of
//! doubles per particle by Kokkos kernels, and the rank's new particle set assembled from the rows
//! that stayed and the rows received. The field list drives the packing: a field added to it
//! travels without a change here. Contact and wall histories travel separately (not yet).
//!
//! Every value type of the list (double, float, int) is exact in a double, so a particle arrives
//! bit for bit.
#pragma once
#include "kernels/particles.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/ghost_plan.hpp"

#include <Kokkos_Core.hpp>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace rolldem::parallel {

namespace detail {
//! Values per particle of one field View: 1, or the product of its extents after the first.
template <class View>
int columns_of(const View& v) {
  int c = 1;
  for (unsigned r = 1; r < View::rank; ++r)
    c *= static_cast<int>(v.extent(r));
  return c;
}

template <class ExecSpace, class View, class IndexView, class BufferView>
void pack_field(const View& v, const IndexView& rows, const BufferView& buffer, int col,
                ExecSpace space) {
  static_assert(View::rank >= 1 && View::rank <= 3, "pack_field: rank 1 to 3");
  const int e1 = View::rank > 1 ? static_cast<int>(v.extent(1)) : 1;
  const int e2 = View::rank > 2 ? static_cast<int>(v.extent(2)) : 1;
  Kokkos::parallel_for(
      "rolldem::migrate_pack",
      Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rows.extent(0))),
      KOKKOS_LAMBDA(const int m) {
        // nvcc: an extended lambda may not first capture a variable inside `if constexpr`.
        (void)v;
        (void)buffer;
        (void)col;
        (void)e1;
        (void)e2;
        const int i = rows(m);
        if constexpr (View::rank == 1) {
          buffer(m, col) = static_cast<double>(v(i));
        } else if constexpr (View::rank == 2) {
          for (int a = 0; a < e1; ++a)
            buffer(m, col + a) = static_cast<double>(v(i, a));
        } else {
          for (int a = 0; a < e1; ++a)
            for (int b = 0; b < e2; ++b)
              buffer(m, col + a * e2 + b) = static_cast<double>(v(i, a, b));
        }
      });
}

template <class ExecSpace, class View, class BufferView>
void unpack_field(const BufferView& buffer, const View& v, int first, int col, ExecSpace space) {
  using T = typename View::non_const_value_type;
  const int e1 = View::rank > 1 ? static_cast<int>(v.extent(1)) : 1;
  const int e2 = View::rank > 2 ? static_cast<int>(v.extent(2)) : 1;
  Kokkos::parallel_for(
      "rolldem::migrate_unpack",
      Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(buffer.extent(0))),
      KOKKOS_LAMBDA(const int m) {
        (void)v; // nvcc: no first capture inside `if constexpr`
        (void)buffer;
        (void)col;
        (void)e1;
        (void)e2;
        const int i = first + m;
        if constexpr (View::rank == 1) {
          v(i) = static_cast<T>(buffer(m, col));
        } else if constexpr (View::rank == 2) {
          for (int a = 0; a < e1; ++a)
            v(i, a) = static_cast<T>(buffer(m, col + a));
        } else {
          for (int a = 0; a < e1; ++a)
            for (int b = 0; b < e2; ++b)
              v(i, a, b) = static_cast<T>(buffer(m, col + a * e2 + b));
        }
      });
}

template <class ExecSpace, class View, class IndexView>
void copy_field_rows(const View& in, const IndexView& rows, const View& out, ExecSpace space) {
  const int e1 = View::rank > 1 ? static_cast<int>(in.extent(1)) : 1;
  const int e2 = View::rank > 2 ? static_cast<int>(in.extent(2)) : 1;
  Kokkos::parallel_for(
      "rolldem::migrate_keep",
      Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rows.extent(0))),
      KOKKOS_LAMBDA(const int m) {
        (void)in; // nvcc: no first capture inside `if constexpr`
        (void)out;
        (void)e1;
        (void)e2;
        const int i = rows(m);
        if constexpr (View::rank == 1) {
          out(m) = in(i);
        } else if constexpr (View::rank == 2) {
          for (int a = 0; a < e1; ++a)
            out(m, a) = in(i, a);
        } else {
          for (int a = 0; a < e1; ++a)
            for (int b = 0; b < e2; ++b)
              out(m, a, b) = in(i, a, b);
        }
      });
}
} // namespace detail

//! Doubles per particle in a migration row: every field of the list, in list order.
template <class Device, class P>
int particle_row_width(const ParticleViews<Device, P>& p) {
  int width = 0;
  for_each_particle_field([&](const char*, const auto& v) { width += detail::columns_of(v); }, p);
  return width;
}

//! buffer(m, ..) = every field of particle rows(m), in list order (buffer: rows.extent(0) x
//! particle_row_width(p), LayoutRight: one row per particle, one message per neighbour).
template <class ExecSpace, class Device, class P, class IndexView, class BufferView>
void pack_particles(const ParticleViews<Device, P>& p, const IndexView& rows,
                    const BufferView& buffer, ExecSpace space = ExecSpace()) {
  int col = 0;
  for_each_particle_field(
      [&](const char*, const auto& v) {
        detail::pack_field(v, rows, buffer, col, space);
        col += detail::columns_of(v);
      },
      p);
}

//! Particles first .. first + buffer.extent(0) - 1 of p from a packed buffer.
template <class ExecSpace, class Device, class P, class BufferView>
void unpack_particles(const BufferView& buffer, const ParticleViews<Device, P>& p, int first,
                      ExecSpace space = ExecSpace()) {
  int col = 0;
  for_each_particle_field(
      [&](const char*, const auto& v) {
        detail::unpack_field(buffer, v, first, col, space);
        col += detail::columns_of(v);
      },
      p);
}

//! Which of a rank's n particles stay and which leave for which adjacent rank: the sub-domain
//! each centre is in now (half open, as Decomposition::owner). Both lists ascending.
template <class Device>
struct MigrationPlan {
  std::vector<int> neighbors; //!< adjacent ranks, ascending
  std::vector<int> offset;    //!< leaving to neighbors[k]: index(offset[k] .. offset[k+1])
  Kokkos::View<int*, Device> index;
  Kokkos::View<int*, Device> stay; //!< rows that stay
  int count(std::size_t k) const { return offset[k + 1] - offset[k]; }
  Kokkos::View<int*, Device> rows_for(std::size_t k) const {
    return Kokkos::subview(index, Kokkos::make_pair(offset[k], offset[k + 1]));
  }
};

namespace detail {
KOKKOS_INLINE_FUNCTION bool contains(const Box& b, double x, double y, double z) {
  return x >= b.lo[0] && x < b.hi[0] && y >= b.lo[1] && y < b.hi[1] && z >= b.lo[2] && z < b.hi[2];
}

//! The rows of x(0 .. n-1) inside box b, ascending, written at out(first ..); returns how many
//! (out empty: only counts).
template <class ExecSpace, class XView>
int rows_inside(const Box& b, const XView& x, int n,
                const Kokkos::View<int*, typename XView::device_type>& out, int first,
                ExecSpace space) {
  const bool fill = out.extent(0) > 0;
  int count = 0;
  Kokkos::parallel_scan(
      "rolldem::migrate_plan", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
      KOKKOS_LAMBDA(const int i, int& pos, const bool final) {
        const bool in = contains(b, x(i, 0), x(i, 1), x(i, 2));
        if (final && in && fill)
          out(first + pos) = i;
        pos += in ? 1 : 0;
      },
      count);
  return count;
}

inline Box box_of(const SubDomain& s) {
  return {{s.lo[0], s.lo[1], s.lo[2]}, {s.hi[0], s.hi[1], s.hi[2]}};
}
} // namespace detail

//! The migration plan of `rank` for its particles at x (rows 0 .. n-1). Throws
//! std::runtime_error if a particle is in a sub-domain not adjacent to `rank` (it moved farther
//! than a sub-domain's width since the last build: the half-skin rebuild rule prevents it).
template <class ExecSpace, class XView>
MigrationPlan<typename XView::device_type> make_migration_plan(const Decomposition& d, int rank,
                                                               const XView& x, int n,
                                                               ExecSpace space = ExecSpace()) {
  using Device = typename XView::device_type;
  using Index = Kokkos::View<int*, Device>;
  MigrationPlan<Device> plan;
  plan.neighbors = d.neighbors(rank);
  const detail::Box own = detail::box_of(d.bounds(rank));
  const int n_stay = detail::rows_inside(own, x, n, Index(), 0, space);
  plan.stay =
      Index(Kokkos::view_alloc(std::string("migrate_stay"), Kokkos::WithoutInitializing), n_stay);
  detail::rows_inside(own, x, n, plan.stay, 0, space);
  plan.offset.assign(plan.neighbors.size() + 1, 0);
  std::vector<detail::Box> boxes;
  for (std::size_t k = 0; k < plan.neighbors.size(); ++k) {
    boxes.push_back(detail::box_of(d.bounds(plan.neighbors[k])));
    plan.offset[k + 1] = plan.offset[k] + detail::rows_inside(boxes[k], x, n, Index(), 0, space);
  }
  const int leaving = plan.offset.back();
  if (n_stay + leaving != n)
    throw std::runtime_error(
        "migration: " + std::to_string(n - n_stay - leaving) + " particle(s) of rank " +
        std::to_string(rank) +
        " are beyond its adjacent sub-domains (moved farther than a sub-domain since the last "
        "list build)");
  plan.index =
      Index(Kokkos::view_alloc(std::string("migrate_index"), Kokkos::WithoutInitializing), leaving);
  for (std::size_t k = 0; k < boxes.size(); ++k)
    detail::rows_inside(boxes[k], x, n, plan.index, plan.offset[k], space);
  space.fence();
  return plan;
}

//! The rank's particles after a migration: the rows that stayed (in their order), then the
//! received buffers in the given order (neighbour after neighbour, ascending rank).
template <class ExecSpace, class Device, class P, class BufferView>
ParticleViews<Device, P>
assemble_particles(const ParticleViews<Device, P>& p, const Kokkos::View<int*, Device>& stay,
                   const std::vector<BufferView>& received, ExecSpace space = ExecSpace()) {
  int n = static_cast<int>(stay.extent(0));
  for (const auto& b : received)
    n += static_cast<int>(b.extent(0));
  ParticleViews<Device, P> out;
  out.allocate(n);
  for_each_particle_field([&](const char*, const auto& in,
                              const auto& o) { detail::copy_field_rows(in, stay, o, space); },
                          p, out);
  int first = static_cast<int>(stay.extent(0));
  for (const auto& b : received) {
    unpack_particles(b, out, first, space);
    first += static_cast<int>(b.extent(0));
  }
  space.fence();
  return out;
}

} // namespace rolldem::parallel
