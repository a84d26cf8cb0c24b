// Simulation<ExecSpace, P>::write_checkpoint / read_checkpoint: the complete dynamic state as named
// binary fields (kernels/checkpoint.hpp). Included by the per-backend instantiation files.
//
// What is *not* stored is rebuilt identically from the scene or from stored fields: the scene
// itself (the caller constructs the simulation from the same scene first), the pair-parameter
// View and the kernel choice (from the stored contact table and features), the cell list (built
// from scratch at every neighbour build), the neighbour list's second buffer (a rebuild
// rewrites it), the contact index (rebuilt from the stored rows: the same order of every force
// sum), the per-slot results (scratch of one step) and the spatial sort's permutation (a sort is
// always followed at once by a list build, so none is pending between steps).
#pragma once
#include "checkpoint.hpp"
#include "simulation.hpp"

#include <cstdint>
#include <istream>
#include <ostream>

namespace rolldem {

namespace detail {
constexpr const char* kSimulationMagic = "rolldem simulation state";
// Bump when checkpoint_fields or the particle field list (particles.hpp) changes; older
// checkpoints are then refused with a clear message.
// 2: CSR neighbour list, spatial sort; 3: predicted velocities instead of the previous force,
// near-wall mask and the walls at the last build; 4: the precision; 5: no predicted velocities
// (the step's opening lives in the pair_state rows, rebuilt from the particle fields on resume).
constexpr std::uint32_t kSimulationVersion = 5;
} // namespace detail

template <class ExecSpace, class P>
template <class Self, class Archive>
void Simulation<ExecSpace, P>::checkpoint_fields(Self& s, Archive& ar) {
  // A state is read back only by a simulation of the same precision (the fields' scalars).
  int precision = static_cast<int>(P::tag);
  ar("precision", precision);
  if (precision != static_cast<int>(P::tag))
    throw checkpoint::Error(std::string("checkpoint: written in precision ") +
                            precision_name(static_cast<Precision>(precision)) +
                            ", this run is in " + precision_name(P::tag));
  auto& p = s.particles_;
  ar("n", p.n);
  for_each_particle_field(ar, p); // ar("x", p.x), ... in the list's order

  auto& nb = s.neighbors_;
  ar("nb_offset", nb.cur.offset);
  ar("nb_count", nb.cur.count);
  ar("nb_neighbors", nb.cur.neighbors);
  ar("nb_shear", nb.cur.shear);
  ar("nb_spring", nb.cur.spring);
  ar("nb_x_build", nb.x_build);
  ar("nb_skin", nb.skin);
  ar("nb_capacity", nb.capacity);
  ar("nb_pairs", nb.pairs);
  ar("nb_builds", nb.builds);
  ar("nb_rolling_history", nb.rolling_history);

  ar("wall_shear", s.wall_shear_);
  ar("wall_spring", s.wall_spring_);
  ar("wall_load", s.wall_load_);
  ar("wall_touch", s.wall_touch_);
  ar("wall_near", s.wall_near_);
  ar("wall_tangential", s.wall_tangential_);
  ar("walls", s.walls_); // points, normals, velocities, materials
  ar("walls_at_build", s.walls_at_build_);

  ar("table_n_materials", s.table_.n_materials);
  ar("table_pairs", s.table_.pairs);
  ar("features", s.features_);

  ar("gravity", s.gravity_);
  ar("damping_rate", s.damping_rate_);
  ar("dt", s.dt_);
  ar("rayleigh", s.rayleigh_);
  ar("time", s.time_);
  ar("r_max", s.r_max_);
  ar("r_min", s.r_min_);
  ar("steps", s.steps_);
  ar("sort_interval", s.sort_interval_);
  ar("last_sort_step", s.last_sort_step_);
  ar("sorts", s.sorts_);
  ar("layout_version", s.layout_version_);
  ar("loads_valid", s.loads_valid_);
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::write_checkpoint(std::ostream& out) const {
  if (link_) // a sub-domain's rows are not the system's (docs/mpi.md: N -> M checkpoints)
    throw checkpoint::Error("checkpoint: not written by a run on several ranks (not yet)");
  Kokkos::fence();
  checkpoint::Writer w(out);
  w.put_string(detail::kSimulationMagic);
  w.put(detail::kSimulationVersion);
  // Sizes of the scene the state belongs to: reading checks them before anything else.
  const std::uint64_t scene_sizes[3] = {static_cast<std::uint64_t>(n_ids_),
                                        static_cast<std::uint64_t>(n_materials_),
                                        static_cast<std::uint64_t>(walls_.n)};
  w("scene_sizes", scene_sizes);
  checkpoint_fields(*this, w);
  if (!out)
    throw checkpoint::Error("checkpoint: error writing the simulation state");
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::read_checkpoint(std::istream& in) {
  if (link_)
    throw checkpoint::Error("checkpoint: not read by a run on several ranks (not yet)");
  checkpoint::Reader r(in);
  if (r.get_string() != detail::kSimulationMagic)
    throw checkpoint::Error("checkpoint: no simulation state where one was expected");
  if (const auto v = r.get<std::uint32_t>(); v != detail::kSimulationVersion)
    throw checkpoint::Error("checkpoint: simulation state version " + std::to_string(v) +
                            ", this rolldem reads version " +
                            std::to_string(detail::kSimulationVersion));
  std::uint64_t sizes[3];
  r("scene_sizes", sizes);
  const std::uint64_t n_ids = n_ids_, n_mat = n_materials_, n_walls = walls_.n;
  if (sizes[0] != n_ids || sizes[1] != n_mat || sizes[2] != n_walls)
    throw checkpoint::Error("checkpoint: written for a scene of " + std::to_string(sizes[0]) +
                            " particles, " + std::to_string(sizes[1]) + " materials and " +
                            std::to_string(sizes[2]) + " walls; this scene has " +
                            std::to_string(n_ids) + ", " + std::to_string(n_mat) + " and " +
                            std::to_string(n_walls));
  // Read into a copy (Views are replaced, not overwritten), so a failure leaves *this intact.
  Simulation next(*this);
  checkpoint_fields(next, r);

  const auto fail = [](const std::string& why) { throw checkpoint::Error("checkpoint: " + why); };
  const auto& p = next.particles_;
  const auto n = static_cast<size_t>(p.n);
  bool rows_ok = p.n >= 0;
  for_each_particle_field([&](const char*, const auto& v) { rows_ok &= v.extent(0) == n; }, p);
  if (!rows_ok)
    fail("particle arrays do not all hold n = " + std::to_string(p.n) + " particles");
  auto& nb = next.neighbors_;
  const auto cap = static_cast<size_t>(nb.capacity);
  if (nb.capacity < 0 || nb.pairs < 0 || nb.pairs > nb.capacity || nb.cur.count.extent(0) != n ||
      nb.cur.offset.extent(0) != n + 1 || nb.cur.neighbors.extent(0) != cap ||
      nb.cur.shear.extent(0) != cap || nb.cur.spring.extent(0) != (nb.rolling_history ? cap : 0) ||
      nb.x_build.extent(0) != n || next.wall_touch_.extent(0) != n ||
      next.wall_near_.extent(0) != n)
    fail("the neighbour list does not match the particles");
  { // rows packed in order and holding valid, higher indices: the kernels trust them
    const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.cur.offset);
    const auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.cur.count);
    const auto idx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nb.cur.neighbors);
    bool ok = off(0) == 0 && off(n) == nb.pairs;
    for (size_t i = 0; ok && i < n; ++i) {
      ok = cnt(i) >= 0 && off(i + 1) == off(i) + cnt(i);
      for (int k = off(i); ok && k < off(i + 1); ++k)
        ok = idx(k) > static_cast<int>(i) && static_cast<size_t>(idx(k)) < n;
    }
    if (!ok)
      fail("the neighbour list's rows are inconsistent");
  }
  if (next.walls_.n != walls_.n || next.wall_shear_.extent(1) != static_cast<size_t>(walls_.n))
    fail("the checkpoint has " + std::to_string(next.walls_.n) + " walls, the scene " +
         std::to_string(walls_.n));
  if (next.table_.n_materials != n_materials_ ||
      next.table_.pairs.size() != static_cast<size_t>(n_materials_) * n_materials_)
    fail("the contact table does not match the scene's " + std::to_string(n_materials_) +
         " materials");
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
  const auto mat = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.material);
  for (size_t i = 0; i < n; ++i)
    if (id(i) < 0 || id(i) >= n_ids_ || mat(i) < 0 || mat(i) >= next.table_.n_materials)
      fail("particle " + std::to_string(i) + " has an id or material outside the scene");

  // The checkpoint's table, not the scene's first one (a stage may have changed it): both the
  // table's and the kernels' scalar.
  next.upload_contact_table();
  next.pick_kernels();
  if (nb.builds > 0)
    nb.build_index(p.n, next.space_);
  ++next.layout_version_; // particle indices may differ from this simulation's: caches refresh
  next.pair_state_fresh_ = false; // the next step opens from the restored particle fields
  *this = next;
}

} // namespace rolldem
