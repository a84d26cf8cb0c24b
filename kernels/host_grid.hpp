// Cell counts and cell coordinates of the host-side grids (slab colouring, spatial sort) that
// stay bounded and defined for any coordinates: a run that blows up has huge, infinite or NaN
// positions until the watchdog stops it, and must not allocate a grid for them (or convert
// them to int, which is undefined behaviour).
#pragma once
#include "types.hpp"

namespace rolldem {

// floor(extent / cell) clamped to [1, cap]; 1 for a NaN or non-positive extent. A smaller count
// only makes cells thicker than `cell`, which every user allows.
inline int grid_cells(real extent, real cell, long cap) {
  const real c = extent / cell; // compared in floating point, before any conversion
  if (!(c >= 2))
    return 1;
  const real bounded = c < static_cast<real>(cap) ? c : static_cast<real>(cap);
  return bounded >= 1 ? static_cast<int>(bounded) : 1;
}

// The cell in [0, cells) of a position already scaled to cell units; NaN -> 0. Also on devices
// (the spatial sort's keys).
KOKKOS_INLINE_FUNCTION int grid_coord(real scaled, int cells) {
  return scaled >= 0 ? (scaled < cells ? static_cast<int>(scaled) : cells - 1) : 0;
}

} // namespace rolldem
