// Wrapping positions back into a periodic box, at list builds only (between builds a particle
// drifts at most half a skin past a face, which the per-slot images already cover). Each wrap
// counts in the particle's image counter, so x + image * length is the unwrapped motion.
#pragma once
#include "pair_state.hpp"
#include "periodic_box.hpp"

#include <type_traits>

namespace rolldem {

//! Wraps the n particles' x into [lo, lo + length) along every periodic axis of `box`,
//! counting each wrap in `image`; the rows' positions (when `rows` has them) get the same values.
template <class ExecSpace, class Device, class P>
void wrap_into_box(const ParticleViews<Device, P>& p,
                   const PairStateView<Device, typename P::state>& rows, const PeriodicBox& box,
                   ExecSpace space) {
  using S = typename P::state;
  const bool with_rows = rows.extent(0) >= static_cast<size_t>(p.n);
  Kokkos::parallel_for(
      "rolldem::wrap_into_box", Kokkos::RangePolicy<ExecSpace>(space, 0, p.n),
      KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) {
          if (!box.along(d))
            continue;
          const S lo = static_cast<S>(box.lo[d]), length = static_cast<S>(box.length[d]);
          S x = p.x(i, d);
          int w = 0;
          if (x >= lo + length)
            w = 1;
          else if (x < lo)
            w = -1;
          if (w == 0)
            continue;
          x = w > 0 ? x - length : x + length;
          p.x(i, d) = x;
          p.image(i, d) += w;
          if (with_rows)
            rows(i, pair_state::kX + d) = x;
        }
      });
}

//! Component d of particle i's unwrapped position, x + image * length, in double (the length
//! rounded to the positions' scalar first, as the wrap subtracted it).
template <class Particles>
KOKKOS_INLINE_FUNCTION real unwrapped(const Particles& p, const PeriodicBox& box, int i, int d) {
  using S = std::decay_t<decltype(p.x(i, d))>;
  const real x = static_cast<real>(p.x(i, d));
  if (!box.along(d))
    return x;
  return x + static_cast<real>(p.image(i, d)) * static_cast<real>(static_cast<S>(box.length[d]));
}

} // namespace rolldem
