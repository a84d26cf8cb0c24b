//! The domain decomposition (docs/mpi.md): a regular grid of nx x ny x nz sub-domains over a box,
//! one per MPI rank, rank = ix + nx (iy + ny iz). Pure host geometry: no MPI, no Kokkos, so every
//! rule is tested in one process (tests/test_decomposition.cpp).
//!
//! The cut planes divide the box (the particles' bounding box when the run decomposes) evenly, or
//! where a rebalance moved them (Decomposition::rebalanced);
//! the outer faces of the outer sub-domains are open (they reach to +-infinity), so a particle
//! that leaves the box still has an owner: the rank whose slab it is in along every axis.
#pragma once
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rolldem::parallel {

using Vec3d = std::array<double, 3>;
using Int3 = std::array<int, 3>;

//! A decomposition that cannot run (the run stops before any step, exit status 2).
class DecompositionError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! What the decomposition is made from.
struct DecompositionRequest {
  Vec3d lo{0, 0, 0}, hi{0, 0, 0}; //!< the box to divide [m] (hi >= lo in every axis)
  int ranks = 1;                  //!< MPI ranks of the run
  std::optional<Int3> grid;       //!< [parallel] ranks_grid; empty: chosen (choose_grid)
  //! Where ranks_grid is written ("scene.toml:12:14: parallel.ranks_grid"), for messages.
  std::string grid_where = "parallel.ranks_grid";
  //! The interaction range 2 r_max + skin [m]: the widest pair the neighbour list holds. No
  //! sub-domain may be thinner, so ghosts only ever come from the 26 adjacent sub-domains.
  double range = 0;
  Vec3d gravity{0, 0, 0}; //!< the axis along gravity is cut only if no other grid fits
  //! Periodic axes: lo..hi is then the periodic box along them (its faces wrap), and the
  //! first and last slabs along the axis are adjacent.
  std::array<bool, 3> periodic{false, false, false};
};

//! One sub-domain: [lo, hi) in every axis (outer faces at -inf / +inf).
struct SubDomain {
  Vec3d lo, hi;
  //! Squared distance from a point to the sub-domain (0 inside).
  double distance2(const Vec3d& x) const;
};

//! The grid for `ranks` sub-domains over a box of edges `length` with sub-domains at least
//! `range` wide: among the factorizations nx ny nz = ranks that fit, those that do not cut the
//! axis of gravity (a pile is cut in x and y: its weight sits on the floor, so cutting z loads
//! the bottom ranks), then the least cut surface (sum over cuts of the cut plane's area: the
//! ghost volume), then the most cuts along x, then along y. Throws DecompositionError if none
//! fits.
Int3 choose_grid(const Vec3d& length, int ranks, double range, const Vec3d& gravity);

//! The axis along the gravity vector (largest |component|), or -1 for no gravity.
int vertical_axis(const Vec3d& gravity);

//! Sum over the cut planes of their areas in the box: the ghost layer's area.
double cut_surface(const Int3& grid, const Vec3d& length);

//! Particles counted along each axis in equal bins over [lo, hi] (the first and last bins also
//! count those beyond): what a rebalance moves the cut planes by, summed over the ranks.
struct AxisHistograms {
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};
  std::array<std::vector<double>, 3> bins;
  //! The bin of coordinate v along axis a.
  int bin(int a, double v) const;
};

class Decomposition {
public:
  //! Checks the request and makes the decomposition. Throws DecompositionError, naming the key
  //! and the numbers, on a grid that does not multiply to the rank count, a grid entry < 1, a
  //! sub-domain thinner than the interaction range, or no grid that fits.
  static Decomposition make(const DecompositionRequest& request);

  const Int3& grid() const { return grid_; }
  int ranks() const { return grid_[0] * grid_[1] * grid_[2]; }
  Int3 coords(int rank) const;
  int rank_of(const Int3& c) const { return c[0] + grid_[0] * (c[1] + grid_[1] * c[2]); }
  //! The sub-domain of a rank; outer faces are open (+-infinity).
  SubDomain bounds(int rank) const;
  //! The rank owning point x: its slab along every axis (x exactly on a cut plane belongs to
  //! the upper sub-domain); any finite point has one owner.
  int owner(const Vec3d& x) const;
  //! The ranks adjacent to `rank` (sharing a face, an edge or a corner), ascending: at most 26.
  //! Along a periodic axis the first and last slabs are adjacent (never the rank itself: one
  //! rank along a periodic axis wraps its own pairs, kernels/periodic_box.hpp).
  std::vector<int> neighbors(int rank) const;
  //! The sub-domain with its faces on the periodic box along the periodic axes (bounds() keeps
  //! them open): what the ghost plan measures minimum-image distances to.
  SubDomain periodic_bounds(int rank) const;
  //! The periodic length along an axis, or 0 where it is not periodic.
  double period(int axis) const { return periodic_[axis] ? hi_[axis] - lo_[axis] : 0.0; }
  //! The same grid with the cut planes moved toward the weighted quantiles k / n of `h` along
  //! each cut axis (rebalancing: every slab then holds about as many particles). Each cut stays
  //! at least the interaction range inside the two slabs it divides now, so a particle within
  //! half a skin of its old sub-domain moves at most to an adjacent one (whom migration sends
  //! to), and no inner slab becomes thinner than the range; a cut that cannot move stays.
  Decomposition rebalanced(const AxisHistograms& h) const;
  //! The inner cut planes along an axis (grid[axis] - 1 of them, ascending).
  const std::vector<double>& cuts(int axis) const { return cuts_[axis]; }
  double range() const { return range_; }
  const Vec3d& box_lo() const { return lo_; }
  const Vec3d& box_hi() const { return hi_; }

private:
  Int3 grid_{1, 1, 1};
  Vec3d lo_{0, 0, 0}, hi_{0, 0, 0};
  double range_ = 0;
  std::array<std::vector<double>, 3> cuts_;
  std::array<bool, 3> periodic_{false, false, false};
};

//! "2 x 2 x 1"
std::string grid_text(const Int3& grid);

} // namespace rolldem::parallel
