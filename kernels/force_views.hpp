// Everything the two force launches of a step read and write (force_dispatch.hpp): the pair
// launch evaluates every slot of the half list into per-slot results, the particle launch sums
// each particle's slots, adds gravity and its wall contacts, finishes the step's kick and opens
// the next step into the particle's pair_state row.
#pragma once
#include "contact_index.hpp"
#include "contact_law.hpp"
#include "neighbor_list.hpp"
#include "pair_state.hpp"
#include "particles.hpp"
#include "periodic_box.hpp"
#include "walls.hpp"

#include <string>

namespace rolldem {

// wall_load(i, w, 3) when particle i does not touch wall w.
constexpr real kNoContactZ = -1e300;

//! Per-slot results of the pair launch, one row per slot of the neighbour list (SoA: each
//! component contiguous, so a SIMD lane loop stores whole vectors). Seen from the row's
//! particle i: the reaction on the neighbour j is -force, rj n_cross_ft - rolling.
template <class ExecSpace, class F = real>
struct SlotResults {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using view = Kokkos::View<F* [3], Kokkos::LayoutLeft, device_type>;
  view force;      // (capacity) contact force on i; 0 when the pair is apart
  view n_cross_ft; // (capacity, or empty without friction) n x tangential force on i
  view rolling;    // (capacity, or empty without rolling) rolling moment on i

  void allocate(int capacity, bool friction, bool roll) {
    auto fit = [](view& v, const char* name, int rows) {
      if (static_cast<int>(v.extent(0)) != rows)
        v = view(Kokkos::view_alloc(std::string(name), Kokkos::WithoutInitializing), rows);
    };
    fit(force, "slot_force", capacity);
    fit(n_cross_ft, "slot_n_cross_ft", friction ? capacity : 0);
    fit(rolling, "slot_rolling", roll ? capacity : 0);
  }
};

//! P: the precision (kernels/precision.hpp); S its state scalar, F its force scalar.
template <class ExecSpace, class P = DoublePrecision>
struct ForceViews {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using precision = P;
  using S = typename P::state;
  using F = typename P::force;
  ParticleViews<device_type, P> p;
  PairStateView<device_type, S> state; // packed particle rows (pair_state.hpp): the kinematics
                                       // both launches read; the particle launch's prediction
  typename NeighborList<ExecSpace, P>::Buffers nb;
  ContactIndex<ExecSpace> index;
  SlotResults<ExecSpace, F> slot;
  int n_slots;     // slots in use (NeighborList::pairs)
  int ghost_slots; // first slot of the ghost rows (a sub-domain of several; else n_slots)
  Kokkos::View<const int*, device_type> material; // of every row, ghosts too (p.material on one
                                                  // rank)
  bool vector_lanes; // pair launch: SIMD lanes over every slot, or a scalar loop skipping pairs
                     // apart
  Kokkos::View<F** [3], device_type> wall_shear;   // (n, n_walls)
  Kokkos::View<F** [3], device_type> wall_spring;  // (n, n_walls) or empty
  Kokkos::View<real** [4], device_type> wall_load; // (n, n_walls): force on the wall, contact z
  Kokkos::View<unsigned*, device_type> wall_touch; // (n): bit w = history of wall w may be non-zero
  Kokkos::View<unsigned*, device_type> wall_near;  // (n): bit w = within r + skin at the build
  unsigned wall_tangential; // bit w: wall w has friction or rolling with some material
  Kokkos::View<const PairParamsT<F>*, device_type> pairs;
  int n_materials;
  int one_pair; // pairs index when every particle has the same material (walls aside), else -1
  WallSet walls;
  Vec3 gravity;
  StepConstantsT<F> k;
  bool kick;    // finish the step: v, omega += dt/2 a(t + dt) (false: re-evaluate only)
  real half_dt; // dt/2
  real decay;   // background damping factor of the kick (1 = none)
  bool predict; // with kick: open the next step into the rows (integrator.hpp, predict_row)
  S dt;         // the next step's dt
  Kokkos::View<S* [3], device_type> x_build; // the list's build positions: the skin check
  PeriodicBox box{}; // periodic axes: a slot's partner is shifted by its image code (nb.image)
};

} // namespace rolldem
