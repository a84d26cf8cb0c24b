// What a Simulation asks of the other sub-domains when it is one of several (docs/mpi.md).
// kernels/ knows no MPI: parallel/sub_domain_run.hpp implements this interface over a
// Communicator; a Simulation without a link (the default) is the whole system and never calls it.
//
// With a link, the Simulation's rows are its owned particles (0 .. n_owned - 1, the particle
// Views) followed by ghost rows (n_owned .. n_owned + n_ghost - 1) that exist only in the
// pair-state View, the material and the key (global id) Views: copies of other ranks' particles
// within the interaction range, refreshed every step. The calls are host-side and few per step
// (one reduction, one ghost update); a virtual call there costs nothing measurable.
#pragma once
#include "neighbor_list.hpp"
#include "pair_histories.hpp"
#include "pair_state.hpp"
#include "particles.hpp"
#include "simulation_config.hpp"

#include <vector>

namespace rolldem {

//! The Simulation's rows as the link reads and replaces them (references to its members).
template <class ExecSpace, class P>
struct SubDomainRows {
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using F = typename P::force;
  ParticleViews<device_type, P>& particles;             // owned rows
  PairStateView<device_type, typename P::state>& state; // owned, then ghost rows
  Kokkos::View<F** [3], device_type>& wall_shear;       // (owned, walls)
  Kokkos::View<F** [3], device_type>& wall_spring;      // (owned or 0, walls)
  Kokkos::View<unsigned*, device_type>& wall_touch;     // (owned)
  Kokkos::View<int*, device_type>& material;            // owned, then ghost rows
  Kokkos::View<int*, device_type>& key;                 // global ids, same rows
  int& n_ghost;                                         // ghost rows after the owned
  const NeighborList<ExecSpace, P>& neighbors;          // the list of the last build
  int n_walls;
};

template <class ExecSpace, class P>
class SubDomainLink {
public:
  using Rows = SubDomainRows<ExecSpace, P>;
  using device_type = typename Rows::device_type;
  virtual ~SubDomainLink() = default;

  //! The largest value over all ranks (the skin check: every rank rebuilds together).
  virtual real max_over_ranks(real local) = 0;
  //! Sum over all ranks (wall loads, energies: once per output row, not per step).
  virtual double sum_over_ranks(double local) = 0;
  virtual long sum_over_ranks(long local) = 0;
  //! Every rank's particles, on every rank, in id order (outputs: packs, frames, final states).
  virtual std::vector<ParticleState> gather(const std::vector<ParticleState>& local) = 0;
  //! Every rank's rows of `width` doubles, concatenated in rank order, on every rank.
  virtual std::vector<double> all_rows(const std::vector<double>& mine, int width) = 0;
  //! Every rank's particles with every field, on every rank, in id order (frames).
  virtual ParticleViews<device_type, P>
  gather_particles(const ParticleViews<device_type, P>& local) = 0;
  //! At a list build, the opening committed to the particle Views: the particles whose centre
  //! left the sub-domain move to their owner with every field, their pair-state row, wall
  //! histories and contact-history records (kept by the link until attach_histories). The first
  //! call keeps this rank's particles of the whole system every rank started from. Ghost rows
  //! are dropped (n_ghost = 0).
  virtual void migrate(Rows& rows) = 0;
  //! The owned rows were reordered (perm[new] = old) after migrate: the held records follow.
  virtual void permute(const Kokkos::View<int*, device_type>& perm) = 0;
  //! After migrate (and a sort): appends the ghost rows of this build (their complete pair-state
  //! rows, material and key) and fixes the ghost plan until the next build.
  virtual void make_ghosts(Rows& rows) = 0;
  //! The list just built: every slot takes its history from the held records (zero for a new
  //! contact).
  virtual void attach_histories(NeighborList<ExecSpace, P>& list, const Rows& rows) = 0;
  //! Every step between builds: the ghost rows' pair-state rows from their owners' current rows.
  virtual void update_ghosts(Rows& rows) = 0;
  //! The rows hold the whole system again, in id order (a checkpoint read on any rank count),
  //! with `records` (one set per row): the next migrate keeps this rank's particles and their
  //! records, as the first one did.
  virtual void restart(const ParticleHistories<device_type, typename P::force>& records) = 0;
};

} // namespace rolldem
