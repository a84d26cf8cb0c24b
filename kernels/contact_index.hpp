// The two indices that turn the half neighbour list into a flat list of contacts: the owner
// (row i) of every slot, so a contact kernel runs one slot per lane or thread without knowing
// rows, and the column index (for each particle j, the slots where it is the neighbour, in
// ascending slot order), so every particle gathers its contacts' forces itself: no scatter, no
// atomics, and one fixed order of every sum on every backend (Serial == OpenMP == GPU).
// Built at every list rebuild (count -> scan -> fill, then each column sorted).
// On CPUs also the list of particles the blocked force launch must sum after all its stripes
// (force_dispatch.hpp): those whose column reaches a row of an earlier stripe.
#pragma once
#include "types.hpp"

namespace rolldem {

template <class ExecSpace>
struct ContactIndex {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using int_view = Kokkos::View<int*, device_type>;

  int_view owner;      // (capacity) row of each slot
  int_view col_offset; // (n + 1) start of each particle's column in col_slot
  int_view col_slot;   // (capacity) slots whose neighbour is this particle, ascending
  int_view deferred;   // (n_deferred) particles reached from an earlier stripe, ascending
  int n_deferred = 0;
  int stripes = 0; // the stripes `deferred` was made for (0: none made)

  // The blocked launch's stripes: stripe t holds rows stripe_begin(t) .. stripe_begin(t+1) - 1.
  KOKKOS_INLINE_FUNCTION static int stripe_begin(int n, int stripes, int t) {
    return static_cast<int>(static_cast<long>(n) * t / stripes);
  }
  KOKKOS_INLINE_FUNCTION static int stripe_of(int n, int stripes, int i) {
    int t = static_cast<int>(static_cast<long>(i) * stripes / n);
    while (stripe_begin(n, stripes, t + 1) <= i)
      ++t;
    return t;
  }
  // The smallest row whose slots reach particle i (its column's first slot), or i if none: i's
  // sums are complete once the slots of rows from there to i have been evaluated.
  KOKKOS_INLINE_FUNCTION int first_row_reaching(const int i) const {
    const int c = col_offset(i);
    return c < col_offset(i + 1) ? owner(col_slot(c)) : i;
  }
  // The stripes a CPU launch over `space` uses (none on devices: one slot per thread there).
  static int stripes_for(int n, ExecSpace space) {
    if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace,
                                             typename ExecSpace::memory_space>::accessible)
      return n > 0 ? (space.concurrency() < n ? space.concurrency() : n) : 0;
    else
      return 0;
  }

  // offset/count/neighbors: the CSR rows of the half list (neighbor_list.hpp), `pairs` slots;
  // `summed`: the rows 0 .. summed - 1 the particle launch sums (the owned ones of a sub-domain,
  // whose ghost rows follow; n on one rank), which the stripes and the deferred list are of.
  void build(const int_view& offset, const int_view& count, const int_view& neighbors, int n,
             int pairs, ExecSpace space = ExecSpace(), int summed = -1) {
    if (summed < 0)
      summed = n;
    Kokkos::Profiling::pushRegion("rolldem::contact_index");
    const size_t cap = neighbors.extent(0);
    if (owner.extent(0) != cap) {
      owner = int_view(Kokkos::view_alloc("slot_owner", Kokkos::WithoutInitializing), cap);
      col_slot = int_view(Kokkos::view_alloc("col_slot", Kokkos::WithoutInitializing), cap);
    }
    if (col_offset.extent(0) != static_cast<size_t>(n + 1))
      col_offset = int_view("col_offset", n + 1);
    auto own = owner, coff = col_offset, cs = col_slot;
    int_view fill("col_fill", n);
    Kokkos::deep_copy(space, coff, 0);
    Kokkos::parallel_for(
        "rolldem::contact_index_count", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          for (int k = offset(i); k < offset(i) + count(i); ++k) {
            own(k) = i;
            Kokkos::atomic_add(&coff(neighbors(k) + 1), 1);
          }
        });
    Kokkos::parallel_scan(
        "rolldem::contact_index_scan", Kokkos::RangePolicy<ExecSpace>(space, 0, n + 1),
        KOKKOS_LAMBDA(const int j, int& sum, const bool final) {
          sum += coff(j);
          if (final)
            coff(j) = sum;
        });
    Kokkos::parallel_for(
        "rolldem::contact_index_fill", Kokkos::RangePolicy<ExecSpace>(space, 0, pairs),
        KOKKOS_LAMBDA(const int k) {
          const int j = neighbors(k);
          cs(coff(j) + Kokkos::atomic_fetch_add(&fill(j), 1)) = k;
        });
    // The fill order depends on thread timing: sort each (short) column.
    Kokkos::parallel_for(
        "rolldem::contact_index_sort", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int j) {
          for (int a = coff(j) + 1; a < coff(j + 1); ++a) {
            const int k = cs(a);
            int b = a;
            for (; b > coff(j) && cs(b - 1) > k; --b)
              cs(b) = cs(b - 1);
            cs(b) = k;
          }
        });
    build_deferred(summed, stripes_for(summed, space), space);
    Kokkos::Profiling::popRegion();
  }

  // The particles i with first_row_reaching(i) < the start of i's stripe (count -> scan -> fill,
  // ascending), for `s` stripes (s <= 1: none).
  void build_deferred(int n, int s, ExecSpace space) {
    stripes = s;
    n_deferred = 0;
    if (s <= 1) {
      deferred = int_view();
      return;
    }
    if (deferred.extent(0) != static_cast<size_t>(n))
      deferred = int_view(Kokkos::view_alloc("deferred", Kokkos::WithoutInitializing), n);
    const ContactIndex self = *this;
    auto out = deferred;
    Kokkos::parallel_scan(
        "rolldem::contact_index_deferred", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i, int& count, const bool final) {
          if (self.first_row_reaching(i) < stripe_begin(n, s, stripe_of(n, s, i))) {
            if (final)
              out(count) = i;
            ++count;
          }
        },
        n_deferred);
  }
};

} // namespace rolldem
