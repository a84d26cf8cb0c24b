// One DEM system on one Kokkos execution space, in one precision (kernels/precision.hpp): the
// particle Views, the neighbour list with its contact history, the walls and the contact table,
// advanced by velocity Verlet. Explicitly instantiated for every enabled backend and precision,
// one translation unit each (simulation_<backend>_<precision>.cpp).
#pragma once
#include "contact_table.hpp"
#include "force_views.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "simulation_config.hpp"
#include "sub_domain_link.hpp"
#include "wall_load.hpp"
#include "walls.hpp"

#include <algorithm>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace rolldem {

namespace checkpoint {
class Reader;
}

// Wall-clock seconds per phase of step(), accumulated while profiling is on (each phase is
// fenced, so turn it on only for benchmarks: the fences cost a little on GPUs).
struct StepProfile {
  double integrate = 0; // predict_rows / commit_prediction, when they run (the closing kick and
                        // the next opening run in the particle launch)
  double neighbor = 0;  // cell binning + list fill + history transfer (rebuild steps only)
  double forces = 0;    // pair launch + particle launch (sums, walls, gravity, kicks, drift)
  long steps = 0;
  long builds = 0;
  double total() const { return integrate + neighbor + forces; }
};

template <class ExecSpace, class Precision = DoublePrecision>
class Simulation {
public:
  using execution_space = ExecSpace;
  using precision = Precision;
  using device_type = Kokkos::Device<ExecSpace, typename ExecSpace::memory_space>;
  using Particles = ParticleViews<device_type, Precision>;

  using Link = SubDomainLink<ExecSpace, Precision>;

  //! Uploads the config's particles, walls and contact table (setup/simulation_config.hpp).
  //! With a link (parallel/sub_domain_run.hpp) the simulation is one sub-domain of several: every
  //! rank constructs it from the whole config, and the first list build keeps this rank's
  //! particles. Every rank must then make the same calls in the same order (they communicate).
  explicit Simulation(const SimulationConfig& config, ExecSpace space = ExecSpace(),
                      std::shared_ptr<Link> link = nullptr);

  // Advances one step. With record_loads, the step also fills the per-wall loads.
  void step(bool record_loads = false);

  // Replaces the contact table (e.g. a stage switches friction on) and re-picks the kernel.
  void set_contact_table(const ContactTable& table);
  void set_wall_velocity(int wall, const Vec3& velocity);
  //! Builds the neighbour list now, between two steps (with a link: migration, the ghosts, the
  //! keyed list and the histories attached by partner id), not waiting for the skin check. The
  //! state is unchanged; the next step's sums may come in another order.
  void rebuild_now() {
    rebuild_neighbors();
    pair_state_fresh_ = false;
  }
  // Removes every particle whose centre has z > z_max; returns how many were removed.
  int remove_above(real z_max);
  // Sets the displacement reference x_ref = x.
  void reset_reference();
  void set_dt(double dt) {
    pair_state_fresh_ &= dt == dt_; // the pending opening drifted by the old dt
    dt_ = dt;
  }
  // Background damping rate [1/s] (0 = off): v, w *= exp(-rate dt) every step.
  void set_damping_rate(double rate) { damping_rate_ = rate; }
  // Verlet skin as a fraction of the smallest radius; the list is rebuilt at the next step.
  void set_skin_fraction(double fraction) {
    neighbors_.skin = fraction * r_min_;
    neighbors_.invalidate_positions();
    pair_state_fresh_ = false; // its skin check was against the old build positions
  }

  // Spatial sorting for cache locality (spatial_sort.hpp): at a list rebuild, when at least
  // this many steps have passed since the last sort (0 = never; CPU backends only).
  void set_sort_interval(long steps) { sort_interval_ = steps; }
  long sorts() const { return sorts_; }
  // Changes whenever particle indices change (sorting, removal): index caches must refresh.
  long layout_version() const { return layout_version_; }
  // Current index of every particle id (input order), -1 for removed ones.
  std::vector<int> index_of_ids() const;

  //! Host copy of the current state in id (input) order, whatever the current memory order;
  //! setup::scene_particles names it for pack files.
  std::vector<ParticleState> snapshot() const;
  double total_mass() const; // [kg]; with a link, of the whole system

  //! The sub-domain link (null: the simulation is the whole system), and the rows it adds.
  Link* link() const { return link_.get(); }
  int ghosts() const { return n_ghost_; }
  //! With a link: the global id of every row of the list (owned, then ghosts).
  const Kokkos::View<int*, device_type>& row_keys() const { return row_key_; }

  // Per-phase timing of step() (fenced); for benchmarks.
  void set_profiling(bool on) { profiling_ = on; }
  const StepProfile& profile() const { return profile_; }
  void reset_profile() { profile_ = StepProfile{}; }

  // With a link, these three are of the whole system (sums over the ranks).
  double kinetic_energy() const;            // translational + rotational [J]
  std::vector<WallLoad> wall_loads() const; // per wall, from the last recording step

  // Writable particle Views: the next step then opens from them (a pending opening computed from
  // the old values is dropped). Write through this accessor, not through a copy of a handle.
  Particles& particles() {
    pair_state_fresh_ = false;
    return particles_;
  }
  const Particles& particles() const { return particles_; }
  //! The whole system's particles: these Views on one rank; with a link, every rank's gathered
  //! in id order (collective; a copy made per call, for frames).
  Particles whole_particles() const {
    return link_ ? link_->gather_particles(particles_) : particles_;
  }
  const NeighborList<ExecSpace, Precision>& neighbors() const { return neighbors_; }
  //! The per-slot results of the last force evaluation (a step, the construction or a trim;
  //! not a checkpoint's restore, which leaves them to the next step): the slots of
  //! neighbors().cur at the particle Views' positions.
  const SlotResults<ExecSpace, typename Precision::force>& slot_results() const { return slot_; }
  //! The packed rows the pair launch reads (pair_state.hpp): owned, then ghost rows.
  const PairStateView<device_type, typename Precision::state>& pair_state_rows() const {
    return pair_state_;
  }
  const WallSet& walls() const { return walls_; }
  //! The periodic axes (none: a walled scene); positions wrap into it at list builds.
  const PeriodicBox& periodic_box() const { return box_; }
  //! Some particle is fixed (held in place: inverse mass and inertia 0).
  bool any_fixed() const { return any_fixed_; }
  const ContactTable& contact_table() const { return table_; }
  // The contact table on the device (what the force kernel reads), for the watchdog's scan.
  const Kokkos::View<PairParams*, device_type>& pair_params() const { return pairs_; }
  const Vec3& gravity() const { return gravity_; }
  const SceneFeatures& features() const { return features_; }
  const std::string& kernel_name() const { return kernel_name_; }
  //! Names of particles (by id) and walls, for messages.
  const SimulationLabels& labels() const { return labels_; }
  //! The watchdog limits the config gave (kernels/watchdog.hpp).
  const WatchdogSettings& watchdog_settings() const { return watchdog_settings_; }
  //! Particles the simulation started with (ids run 0 .. initial_particles() - 1).
  int initial_particles() const { return n_ids_; }

  // The pair launch's loop (pair_forces.hpp): SIMD lanes over every slot from this many
  // particles on, a scalar loop skipping pairs apart below. Measured (docs/results.md): the
  // scalar loop is faster while the particles' data sit in cache (2,187 spheres: 88 against
  // 115-170 ns per particle-step on one core), the SIMD lanes once they do not (27,384: 208
  // against 215 on one core, 82-85 against 107 on two). The threshold lies between the two
  // measured sizes and is not tuned further.
  static constexpr int kVectorLanesFrom = 10000;
  double dt() const { return dt_; }
  double rayleigh_dt() const { return rayleigh_; } // Rayleigh time of the smallest particle
  // The step CDT's stick spring is sized for (kernels/contact_law.hpp): the default step,
  // 0.2 Rayleigh times, or dt if larger. So its stiffness is a property of the scene, not of
  // dt_fraction (finer steps converge to one model), and a coarser step stays stable.
  double stick_dt() const { return std::max(dt_, kStickRayleighFraction * rayleigh_); }
  static constexpr double kStickRayleighFraction = 0.2;
  double time() const { return time_; }
  long steps() const { return steps_; }
  int n() const { return particles_.n; }
  double max_radius() const { return r_max_; }

  using ForceFn = real (*)(const ForceViews<ExecSpace, Precision>&, ExecSpace);

  // Checkpoints (kernels/simulation_checkpoint.hpp): the complete dynamic state, so that a
  // simulation constructed from the same scene and loaded from a checkpoint continues bit for
  // bit as the one that wrote it. read_checkpoint throws checkpoint::Error (and leaves this
  // simulation unchanged) on a checkpoint of another version, scene or a truncated one.
  //! With a link the checkpoint is the whole system's state in id order (the "whole" form,
  //! collective: every rank gets the same bytes), which a run on any rank count reads: it
  //! decomposes afresh and builds its lists at once, the contact histories attached by partner
  //! id. read_checkpoint reads either form, with a link or without.
  void write_checkpoint(std::ostream& out) const;
  void read_checkpoint(std::istream& in);
  //! The whole form also on one rank (what a run on several ranks writes).
  void write_whole_checkpoint(std::ostream& out) const;
  //! The last read_checkpoint restored a whole state (its lists built afresh).
  bool restored_whole() const { return restored_whole_; }

private:
  // Every field of a checkpoint, in order: the one list to extend when state is added (per-
  // particle fields: ROLLDEM_PARTICLE_FIELDS, kernels/particles.hpp).
  template <class Self, class Archive>
  static void checkpoint_fields(Self& self, Archive& ar);
  template <class Archive>
  static void precision_field(Archive& ar);
  template <class Self, class Archive>
  static void run_fields(Self& self, Archive& ar);
  // The whole system in id order, any rank count (simulation_checkpoint.hpp).
  struct WholeState;
  WholeState whole_state() const; // collective with a link
  template <class Self, class Archive>
  static void whole_fields(Self& self, WholeState& whole, Archive& ar);
  void read_whole_checkpoint(checkpoint::Reader& r);
  void check_scene_sizes(checkpoint::Reader& r) const;
  // Takes the whole state (this rank's share of it with a link) and builds the list at once.
  void restore(const WholeState& whole);
  void pick_kernels();
  // table_ to the device (both scalars) and the walls' tangential mask: what the kernels read.
  void upload_contact_table();
  void compute_forces(bool record, bool advance);
  void upload_particles(const ParticleArrays& list, const std::vector<double>& density);
  void allocate_wall_history();
  bool walls_moved_half_skin() const;
  void sort_particles();
  // With a link: migration, then the sort if due, the ghosts, the keyed build and the histories.
  // rows_hold_opening: called in a step, the rows hold its (committed) opening.
  void rebuild_neighbors(bool rows_hold_opening = false);
  void allocate_pair_state(); // one row per particle and ghost (contents undefined)
  SubDomainRows<ExecSpace, Precision> rows();
  bool any_rank(bool local) const {
    return link_ ? link_->max_over_ranks(local ? 1 : 0) > 0 : local;
  }

  ExecSpace space_;
  std::shared_ptr<Link> link_;
  int n_ghost_ = 0; // ghost rows after the owned ones (a link's; pair_state_, row_*_ only)
  // With a link: the material and global id of every row, ghosts too (the keyed list, the pair
  // launch's materials); without, row_material_ is particles_.material.
  Kokkos::View<int*, device_type> row_material_, row_key_;
  SimulationLabels labels_;
  WatchdogSettings watchdog_settings_;
  int n_ids_ = 0;              // particles at construction: ids are 0 .. n_ids_ - 1
  int n_materials_ = 0;        // of the contact table at construction
  int particle_material_ = -1; // the material of every particle, or -1 if they differ
  using F = typename Precision::force;
  Particles particles_;
  NeighborList<ExecSpace, Precision> neighbors_;
  ContactTable table_;
  SceneFeatures features_;
  Kokkos::View<PairParams*, device_type> pairs_;       // as the table has them (the watchdog's)
  Kokkos::View<PairParamsT<F>*, device_type> pairs_f_; // in the law's scalar (the kernels')
  WallSet walls_;
  PeriodicBox box_;
  bool any_fixed_ = false; // some particle is fixed (inverse mass 0)
  Kokkos::View<F**[3], device_type> wall_shear_, wall_spring_;
  Kokkos::View<real** [4], device_type> wall_load_;
  Kokkos::View<unsigned*, device_type> wall_touch_;
  Kokkos::View<unsigned*, device_type> wall_near_; // bit w: within r + skin of wall w at the build
  WallSet walls_at_build_;         // wall positions at the last list build (rebuild on half skin)
  unsigned wall_tangential_ = 0;   // bit w: wall w has friction or rolling with some material
  SlotResults<ExecSpace, F> slot_; // the pair launch's per-slot results (scratch of a step)
  PairStateView<device_type, typename Precision::state> pair_state_; // packed rows (pair_state.hpp)
  // The rows hold the next step's opening (x(t+dt), v(t+dt/2), ...) from the particle Views'
  // current state and dt_, written by the last step's particle launch; moved2_ is its skin check.
  bool pair_state_fresh_ = false;
  real moved2_ = 0;
  ForceFn force_fn_[2] = {nullptr, nullptr}; // [record]
  std::string kernel_name_;
  Vec3 gravity_{0, 0, 0};
  double damping_rate_ = 0;
  double dt_ = 0, rayleigh_ = 0, time_ = 0, r_max_ = 0, r_min_ = 0;
  long steps_ = 0;
  long sort_interval_ = 1000, last_sort_step_ = -1000000000L, sorts_ = 0, layout_version_ = 0;
  bool loads_valid_ = false;
  bool restored_whole_ = false;
  bool profiling_ = false;
  StepProfile profile_;
};

} // namespace rolldem
