// Member definitions of Simulation<ExecSpace, P>; included only by the instantiation files so
// each backend and precision compiles in its own translation unit.
#pragma once
#include "force_dispatch.hpp"
#include "integrator.hpp"
#include "particle_snapshot.hpp"
#include "periodic_wrap.hpp"
#include "simulation.hpp"
#include "spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rolldem {

template <class ExecSpace, class P>
Simulation<ExecSpace, P>::Simulation(const SimulationConfig& config, ExecSpace space,
                                     std::shared_ptr<Link> link)
    : space_(space), link_(std::move(link)), labels_(config.labels),
      watchdog_settings_(config.watchdog), n_ids_(config.particles.size()),
      n_materials_(config.table.n_materials) {
  if (config.walls.n > kMaxWalls)
    throw std::invalid_argument("Simulation: at most " + std::to_string(kMaxWalls) + " walls");
  gravity_ = config.gravity;
  walls_ = config.walls;
  box_ = config.box;
  neighbors_.box = box_;
  walls_at_build_ = walls_;
  upload_particles(config.particles, config.density);
  rayleigh_ = config.rayleigh_time;
  dt_ = config.dt;
  neighbors_.skin = config.skin_fraction * r_min_;
  set_contact_table(config.table);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::upload_particles(const ParticleArrays& list,
                                                const std::vector<double>& density) {
  const int n = list.size();
  particles_.allocate(n);
  auto h = particles_.create_mirror_view(); // zeroed: force, torque, ... start at 0
  r_max_ = 0;
  r_min_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const int mi = list.material[i];
    const double radius = list.radius[i];
    const double rho = density[mi];
    const double mass = rho * 4.0 / 3.0 * M_PI * radius * radius * radius;
    for (int d = 0; d < 3; ++d) {
      h.x(i, d) = list.position[i][d];
      h.x_ref(i, d) = list.position[i][d];
      h.v(i, d) = list.velocity[i][d];
      h.omega(i, d) = list.angular_velocity[i][d];
    }
    h.radius(i) = radius;
    h.mass(i) = mass;
    // A fixed particle: infinite mass and inertia, so the kicks leave it at rest and a pair
    // with it sees the other body's mass alone (as a wall); the list skips fixed-fixed pairs.
    const bool fixed = !list.fixed.empty() && list.fixed[i];
    h.inv_mass(i) = fixed ? 0 : 1 / mass;
    h.inv_inertia(i) = fixed ? 0 : 1 / (0.4 * mass * radius * radius);
    any_fixed_ |= fixed;
    h.material(i) = mi;
    h.id(i) = i;
    if (!list.image.empty())
      for (int d = 0; d < 3; ++d) {
        h.image(i, d) = list.image[i][d];
        h.x_ref(i, d) = unwrapped(h, box_, i, d); // the reference is the unwrapped position
      }
    r_max_ = std::max(r_max_, radius);
    r_min_ = std::min(r_min_, radius);
    particle_material_ = i == 0 || mi == particle_material_ ? mi : -2;
  }
  particle_material_ = std::max(particle_material_, -1); // -2 (mixed) and empty: -1
  for_each_particle_field([](const char*, auto& v, const auto& m) { Kokkos::deep_copy(v, m); },
                          particles_, h);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::allocate_wall_history() {
  const int n = particles_.n, nw = walls_.n;
  if (wall_shear_.extent(0) != static_cast<size_t>(n) ||
      wall_shear_.extent(1) != static_cast<size_t>(nw)) {
    wall_shear_ = decltype(wall_shear_)("wall_shear", n, nw);
    wall_touch_ = decltype(wall_touch_)("wall_touch", n);
  }
  if (wall_load_.extent(0) != static_cast<size_t>(n) ||
      wall_load_.extent(1) != static_cast<size_t>(nw))
    wall_load_ = decltype(wall_load_)("wall_load", n, nw); // scratch of recording steps
  if (wall_near_.extent(0) != static_cast<size_t>(n)) {
    wall_near_ = decltype(wall_near_)("wall_near", n);
    Kokkos::deep_copy(wall_near_, ~0u); // every wall, until the next build marks the near ones
  }
  const int rn = neighbors_.rolling_history ? n : 0;
  if (wall_spring_.extent(0) != static_cast<size_t>(rn) ||
      wall_spring_.extent(1) != static_cast<size_t>(nw))
    wall_spring_ = decltype(wall_spring_)("wall_spring", rn, nw);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::set_contact_table(const ContactTable& table) {
  table_ = table;
  features_ = features_of(table_);
  for (int w = 0; w < walls_.n; ++w) {
    const Vec3 v = walls_.w[w].velocity;
    features_.moving_walls |= v.x != 0 || v.y != 0 || v.z != 0;
  }
  upload_contact_table();
  const bool spring = features_.cdt || features_.epsd; // both rolling models keep a spring
  if (spring != neighbors_.rolling_history) {
    neighbors_.rolling_history = spring;
    neighbors_.invalidate(); // the next build allocates (or drops) the rolling springs
  }
  pick_kernels();
  allocate_wall_history();
  if (any_rank(neighbors_.needs_rebuild(particles_.x, particles_.n, space_)))
    rebuild_neighbors();
  compute_forces(true, false); // forces and wall loads of the current state; histories stay
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::upload_contact_table() {
  pairs_ = Kokkos::View<PairParams*, device_type>("pair_params", table_.pairs.size());
  auto host = Kokkos::create_mirror_view(pairs_);
  for (size_t k = 0; k < table_.pairs.size(); ++k)
    host(k) = table_.pairs[k];
  Kokkos::deep_copy(pairs_, host);
  pairs_f_ = Kokkos::View<PairParamsT<F>*, device_type>("pair_params_f", table_.pairs.size());
  auto host_f = Kokkos::create_mirror_view(pairs_f_);
  for (size_t k = 0; k < table_.pairs.size(); ++k)
    host_f(k) = table_.pairs[k].template as<F>();
  Kokkos::deep_copy(pairs_f_, host_f);
  wall_tangential_ = tangential_walls(table_, walls_);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::pick_kernels() {
  force_fn_[0] = pick_force_kernel<ExecSpace, P>(features_, false);
  force_fn_[1] = pick_force_kernel<ExecSpace, P>(features_, true);
  kernel_name_ = force_kernel_name(features_, P::tag);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::set_wall_velocity(int wall, const Vec3& velocity) {
  walls_.w[wall].velocity = velocity;
  const bool moving = velocity.x != 0 || velocity.y != 0 || velocity.z != 0;
  if (moving && !features_.moving_walls) {
    features_.moving_walls = true;
    pick_kernels();
  }
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::compute_forces(bool record, bool advance) {
  const bool friction = features_.friction, roll = neighbors_.rolling_history;
  slot_.allocate(neighbors_.capacity, friction, roll);
  if (!advance) { // the current state as it is (the dashpots see v, omega)
    allocate_pair_state();
    pack_pair_state(pair_state_, particles_, particles_.v, particles_.omega, space_);
    if (link_) {
      auto r = rows();
      link_->update_ghosts(r);
    }
  } // a step: step() saw to it that the rows hold its opening
  pair_state_fresh_ = false;
  ForceViews<ExecSpace, P> v{
      particles_,
      pair_state_,
      neighbors_.cur,
      neighbors_.index,
      slot_,
      neighbors_.pairs,
      link_ ? neighbors_.first_slot_of_row(particles_.n, space_) : neighbors_.pairs,
      link_ ? row_material_ : particles_.material,
      particles_.n >= kVectorLanesFrom,
      wall_shear_,
      wall_spring_,
      wall_load_,
      wall_touch_,
      wall_near_,
      wall_tangential_,
      pairs_f_,
      table_.n_materials,
      particle_material_ >= 0 ? particle_material_ * table_.n_materials + particle_material_ : -1,
      walls_,
      gravity_,
      StepConstantsT<F>::of(stick_dt(), advance ? dt_ : 0.0),
      advance,
      0.5 * dt_,
      damping_rate_ > 0 ? std::exp(-damping_rate_ * dt_) : 1.0,
      advance && neighbors_.x_build.extent(0) == static_cast<size_t>(particles_.n),
      static_cast<typename P::state>(dt_),
      neighbors_.x_build,
      box_};
  moved2_ = force_fn_[record ? 1 : 0](v, space_);
  pair_state_fresh_ = v.predict;
  loads_valid_ = record;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::allocate_pair_state() {
  const int rows = particles_.n + n_ghost_;
  if (pair_state_.extent(0) != static_cast<size_t>(rows))
    pair_state_ = decltype(pair_state_)(
        Kokkos::view_alloc(std::string("pair_state"), Kokkos::WithoutInitializing), rows);
}

template <class ExecSpace, class P>
SubDomainRows<ExecSpace, P> Simulation<ExecSpace, P>::rows() {
  return {particles_,    pair_state_, wall_shear_, wall_spring_, wall_touch_,
          row_material_, row_key_,    n_ghost_,    neighbors_,   walls_.n};
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::step(bool record_loads) {
  Kokkos::Timer timer;
  // Fenced phase times, only while profiling (benchmarks); otherwise nothing is timed.
  auto lap = [&](double& phase) {
    if (!profiling_)
      return;
    space_.fence();
    phase += timer.seconds();
    timer.reset();
  };
  // The opening half (kick, drift): pending from the last step's particle launch, or now.
  if (!pair_state_fresh_) {
    allocate_pair_state();
    moved2_ = predict_rows<ExecSpace>(particles_, dt_, neighbors_.x_build, pair_state_, space_);
  }
  pair_state_fresh_ = true;
  for (int w = 0; w < walls_.n; ++w)
    walls_.w[w].point += dt_ * walls_.w[w].velocity;
  lap(profile_.integrate);
  // With a link, every rank rebuilds when one must (walls move alike on every rank).
  const real moved2 = link_ ? link_->max_over_ranks(moved2_) : moved2_;
  if (neighbors_.builds == 0 || 4 * moved2 > neighbors_.skin * neighbors_.skin ||
      walls_moved_half_skin()) {
    // The build bins, sorts and marks walls by the particle Views: give them x(t+dt) (and the
    // half-step velocities, which the sort carries along) first.
    commit_prediction(particles_, pair_state_, space_);
    lap(profile_.integrate);
    rebuild_neighbors(true);
    ++profile_.builds;
    lap(profile_.neighbor);
  } else if (link_) { // the ghosts' openings, which their owners' last particle launch wrote
    auto r = rows();
    link_->update_ghosts(r);
  }
  compute_forces(record_loads, true); // ends with the closing kick
  lap(profile_.forces);
  ++profile_.steps;
  time_ += dt_;
  ++steps_;
}

template <class ExecSpace, class P>
bool Simulation<ExecSpace, P>::walls_moved_half_skin() const {
  for (int w = 0; w < walls_.n; ++w) {
    const Vec3 d = walls_.w[w].point - walls_at_build_.w[w].point;
    if (4 * dot(d, d) > neighbors_.skin * neighbors_.skin)
      return true;
  }
  return false;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::rebuild_neighbors(bool rows_hold_opening) {
  // Periodic: wrap first, so that the migration sends a sphere that left through a face to the
  // rank across it (rows that hold the opening keep the same positions as the Views).
  if (box_.any())
    wrap_into_box(particles_, pair_state_, box_, space_);
  if (link_) {
    // The rows travel with their particles and become the ghosts: outside a step, make them
    // the current state first (in a step they hold its opening, committed to the Views).
    // The ghost rows stay counted until the migration drops them: it reads the histories of
    // the last build's list, whose rows they are.
    if (!rows_hold_opening) {
      allocate_pair_state();
      pack_pair_state(pair_state_, particles_, particles_.v, particles_.omega, space_);
      pair_state_fresh_ = false;
    }
    auto r = rows();
    link_->migrate(r);
    ++layout_version_;
    allocate_wall_history(); // wall_near_ for the new count (the histories came with the rows)
  }
  if (sort_interval_ > 0 && steps_ - last_sort_step_ >= sort_interval_)
    sort_particles();
  if (link_) {
    auto r = rows();
    link_->make_ghosts(r);
    const int total = particles_.n + n_ghost_;
    const auto x = Kokkos::subview(pair_state_, Kokkos::ALL, Kokkos::make_pair(0, 3));
    const auto radius = Kokkos::subview(pair_state_, Kokkos::ALL, pair_state::kRadius);
    neighbors_.fixed_test = {};
    if (any_fixed_) // the rows' inverse masses: ghosts' too
      neighbors_.fixed_test = Kokkos::subview(pair_state_, Kokkos::ALL, pair_state::kInvMass);
    neighbors_.build(x, radius, total, r_max_, space_, {row_key_, particles_.n});
    link_->attach_histories(neighbors_, r);
  } else {
    neighbors_.fixed_test = {};
    if (any_fixed_)
      neighbors_.fixed_test = particles_.inv_mass;
    neighbors_.build(particles_.x, particles_.radius, particles_.n, r_max_, space_);
  }
  mark_near_walls(particles_, walls_, neighbors_.skin, wall_near_, space_);
  walls_at_build_ = walls_;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::sort_particles() {
  Kokkos::Profiling::pushRegion("rolldem::spatial_sort");
  const real cell = 2 * r_max_ + neighbors_.skin;
  Kokkos::View<int*, device_type> perm;
  bool identity = true;
  if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace,
                                           typename ExecSpace::memory_space>::accessible) {
    space_.fence();
    const auto order = spatial_order(particles_.x, particles_.n, cell);
    perm = Kokkos::View<int*, device_type>("sort_perm", particles_.n);
    for (int i = 0; i < particles_.n; ++i) {
      perm(i) = order[i];
      identity &= order[i] == i;
    }
  } else {
    // Device backends: the same order, made on the device (one reduction tells the host whether
    // it is the identity).
    perm = spatial_order_in(particles_.x, particles_.n, cell, space_);
    identity = moved_rows(perm, space_) == 0;
  }
  last_sort_step_ = steps_;
  if (!identity) {
    particles_ = gather_particles(particles_, perm, space_, "rolldem::permute_rows");
    permute_rows(wall_shear_, perm, space_);
    permute_rows(wall_spring_, perm, space_);
    permute_rows(wall_load_, perm, space_);
    permute_rows(wall_touch_, perm, space_);
    permute_rows(pair_state_, perm, space_); // a pending opening follows its particles
    if (link_)
      link_->permute(perm); // the contact histories it holds until the build
    else if (neighbors_.builds > 0)
      neighbors_.set_permutation(perm);
    ++sorts_;
    ++layout_version_;
  }
  Kokkos::Profiling::popRegion();
}

template <class ExecSpace, class P>
std::vector<int> Simulation<ExecSpace, P>::index_of_ids() const {
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  std::vector<int> out(n_ids_, -1);
  for (int i = 0; i < particles_.n; ++i)
    out[id(i)] = i;
  return out;
}

template <class ExecSpace, class P>
double Simulation<ExecSpace, P>::kinetic_energy() const {
  const auto p = particles_;
  double ke = 0;
  Kokkos::parallel_reduce(
      "rolldem::kinetic_energy", Kokkos::RangePolicy<ExecSpace>(space_, 0, p.n),
      KOKKOS_LAMBDA(const int i, double& sum) {
        const Vec3 v = vec_cast<real>(load3(p.v, i)), w = vec_cast<real>(load3(p.omega, i));
        // A fixed particle's inverse inertia is 0 (it is at rest: no rotational energy).
        const real rot = p.inv_inertia(i) > 0 ? 0.5 / p.inv_inertia(i) * dot(w, w) : 0.0;
        sum += 0.5 * p.mass(i) * dot(v, v) + rot;
      },
      ke);
  return link_ ? link_->sum_over_ranks(ke) : ke;
}

template <class ExecSpace, class P>
std::vector<WallLoad> Simulation<ExecSpace, P>::wall_loads() const {
  if (!loads_valid_)
    throw std::logic_error("wall_loads(): the last step did not record loads");
  std::vector<WallLoad> out(walls_.n);
  const auto load = wall_load_;
  // Runs on recording steps only; one scalar reduction per quantity keeps it portable.
  for (int w = 0; w < walls_.n; ++w) {
    double f[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d)
      Kokkos::parallel_reduce(
          "rolldem::wall_load_sum", Kokkos::RangePolicy<ExecSpace>(space_, 0, particles_.n),
          KOKKOS_LAMBDA(const int i, double& a) { a += load(i, w, d); }, f[d]);
    int contacts = 0;
    Kokkos::parallel_reduce(
        "rolldem::wall_load_count", Kokkos::RangePolicy<ExecSpace>(space_, 0, particles_.n),
        KOKKOS_LAMBDA(const int i, int& k) { k += load(i, w, 3) > kNoContactZ ? 1 : 0; }, contacts);
    double zmax = 0;
    if (contacts > 0)
      Kokkos::parallel_reduce(
          "rolldem::wall_load_height", Kokkos::RangePolicy<ExecSpace>(space_, 0, particles_.n),
          KOKKOS_LAMBDA(const int i, double& m) { m = load(i, w, 3) > m ? load(i, w, 3) : m; },
          Kokkos::Max<double>(zmax));
    if (link_) { // the whole wall: one reduction per quantity of a recorded row
      for (double& c : f)
        c = link_->sum_over_ranks(c);
      const long total = link_->sum_over_ranks(static_cast<long>(contacts));
      zmax = link_->max_over_ranks(contacts > 0 ? zmax : -std::numeric_limits<real>::max());
      contacts = static_cast<int>(total);
    }
    out[w].force = {f[0], f[1], f[2]};
    out[w].max_contact_z = contacts > 0 ? zmax : 0;
    out[w].contacts = contacts;
  }
  return out;
}

template <class ExecSpace, class P>
std::vector<ParticleState> Simulation<ExecSpace, P>::snapshot() const {
  if (link_)
    return link_->gather(particles_in_id_order(particles_));
  return particles_in_id_order(particles_);
}

template <class ExecSpace, class P>
double Simulation<ExecSpace, P>::total_mass() const {
  const auto m = particles_.mass;
  double sum = 0;
  Kokkos::parallel_reduce(
      "rolldem::total_mass", Kokkos::RangePolicy<ExecSpace>(space_, 0, particles_.n),
      KOKKOS_LAMBDA(const int i, double& a) { a += m(i); }, sum);
  return link_ ? link_->sum_over_ranks(sum) : sum;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::reset_reference() {
  if (!box_.any()) {
    Kokkos::deep_copy(space_, particles_.x_ref, particles_.x);
    return;
  }
  const auto p = particles_;
  const PeriodicBox box = box_;
  Kokkos::parallel_for(
      "rolldem::reset_reference", Kokkos::RangePolicy<ExecSpace>(space_, 0, p.n),
      KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d)
          p.x_ref(i, d) = static_cast<typename P::state>(unwrapped(p, box, i, d));
      });
}

template <class ExecSpace, class P>
int Simulation<ExecSpace, P>::remove_above(real z_max) {
  // Kept rows chosen on the host, then one gather per field: done once per stage, not per step.
  const int n = particles_.n;
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.x);
  std::vector<int> keep;
  keep.reserve(n);
  for (int i = 0; i < n; ++i)
    if (!(x(i, 2) > z_max))
      keep.push_back(i);
  const int removed = n - static_cast<int>(keep.size());
  // With a link every rank goes on together (the rebuild below communicates).
  const long removed_all = link_ ? link_->sum_over_ranks(static_cast<long>(removed)) : removed;
  if (removed_all == 0)
    return 0;
  Kokkos::View<int*, device_type> map("keep", keep.size());
  auto map_h = Kokkos::create_mirror_view(map);
  for (size_t k = 0; k < keep.size(); ++k)
    map_h(k) = keep[k];
  Kokkos::deep_copy(map, map_h);
  particles_ = gather_particles(particles_, map, space_, "rolldem::compact");
  ++layout_version_;
  neighbors_.invalidate(); // indices changed: history restarts from zero
  allocate_wall_history();
  rebuild_neighbors();
  compute_forces(true, false);
  return static_cast<int>(removed_all);
}

} // namespace rolldem
