// The periodic axes of the domain box, and the image shifts of the neighbour list's slots.
// A slot of a pair across a periodic face keeps the partner's index and an image code: the law
// sees x_j + shift - x_i, the minimum-image separation (LAMMPS's domain.cpp idea as a per-slot
// shift instead of ghost copies, so no row is added and no pair is evaluated twice). Positions are
// wrapped into the box at list builds only; the image counters (a particle field) keep the
// unwrapped motion x + image * length for displacements and energies.
#pragma once
#include "types.hpp"

namespace rolldem {

struct PeriodicBox {
  real lo[3] = {0, 0, 0};
  real length[3] = {0, 0, 0}; // hi - lo along each axis (meaningful on periodic axes)
  unsigned axes = 0;          // bit d: periodic along d

  KOKKOS_INLINE_FUNCTION bool any() const { return axes != 0; }
  KOKKOS_INLINE_FUNCTION bool along(int d) const { return (axes >> d & 1u) != 0; }

  // A slot's image code: 2 bits per axis holding s + 1 for the shift s in {-1, 0, 1} of x_j.
  static constexpr unsigned char kNoShift = 0x15; // (0 + 1) on all three axes
  KOKKOS_INLINE_FUNCTION static unsigned char code(int sx, int sy, int sz) {
    return static_cast<unsigned char>((sx + 1) | (sy + 1) << 2 | (sz + 1) << 4);
  }
  KOKKOS_INLINE_FUNCTION static int shift_of(unsigned char c, int d) {
    return static_cast<int>(c >> (2 * d) & 3u) - 1;
  }
  // The shift of x_j for code c, in the positions' scalar S (the length rounded once to S, as
  // the wrap uses it, so a shifted pair has the same bits as the pair inside when exact).
  template <class S>
  KOKKOS_INLINE_FUNCTION Vec3T<S> shift(unsigned char c) const {
    return {static_cast<S>(shift_of(c, 0)) * static_cast<S>(length[0]),
            static_cast<S>(shift_of(c, 1)) * static_cast<S>(length[1]),
            static_cast<S>(shift_of(c, 2)) * static_cast<S>(length[2])};
  }
  // The image offset image * length of a particle, in S.
  template <class S>
  KOKKOS_INLINE_FUNCTION S unwrap(int image, int d) const {
    return static_cast<S>(image) * static_cast<S>(length[d]);
  }
};

} // namespace rolldem
