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
#include "pair_histories.hpp"
#include "simulation.hpp"

#include <algorithm>
#include <cstdint>
#include <istream>
#include <numeric>
#include <ostream>
#include <vector>

namespace rolldem {

namespace detail {
constexpr const char* kSimulationMagic = "rolldem simulation state";
// Bump when checkpoint_fields or the particle field list (particles.hpp) changes; older
// checkpoints are then refused with a clear message.
// 2: CSR neighbour list, spatial sort; 3: predicted velocities instead of the previous force,
// near-wall mask and the walls at the last build; 4: the precision; 5: no predicted velocities
// (the step's opening lives in the pair_state rows, rebuilt from the particle fields on resume).
constexpr std::uint32_t kSimulationVersion = 7; // 6: periodic images (particles, slots); 7: the law
                                                // 7: the contact law (table_law), fn floor
// The whole form (any rank count): bump when whole_fields or the particle field list changes.
constexpr const char* kWholeMagic = "rolldem whole state";
constexpr std::uint32_t kWholeVersion = 1;
} // namespace detail

// The whole system between two steps, in id order, independent of how many ranks held it: every
// particle field, the wall histories and loads, and each particle's contact-history records by
// partner id (kernels/pair_histories.hpp: both particles of a pair hold one, opposite in sign).
// Not in it, because a restore rebuilds them from it: the neighbour list (built at once, its
// histories attached by partner id), the cell list, the contact index, the ghosts and the
// near-wall masks. So a run on M ranks continues an N-rank state exactly at the checkpoint
// (every stored bit), then with the sums of its own decomposition (round-off, docs/mpi.md).
template <class ExecSpace, class P>
struct Simulation<ExecSpace, P>::WholeState {
  Particles particles;
  Kokkos::View<F**[3], device_type> wall_shear, wall_spring; // (n, walls); spring (n or 0, ..)
  Kokkos::View<real** [4], device_type> wall_load;           // of the last recording step
  Kokkos::View<unsigned*, device_type> wall_touch;
  ParticleHistories<device_type, F> records; // one set per particle, partner ids ascending
};

// A state is read back only by a simulation of the same precision (the fields' scalars).
template <class ExecSpace, class P>
template <class Archive>
void Simulation<ExecSpace, P>::precision_field(Archive& ar) {
  int precision = static_cast<int>(P::tag);
  ar("precision", precision);
  if (precision != static_cast<int>(P::tag))
    throw checkpoint::Error(std::string("checkpoint: written in precision ") +
                            precision_name(static_cast<Precision>(precision)) +
                            ", this run is in " + precision_name(P::tag));
}

// The run's scalars both forms store, in this order: the contact table and its features, then
// gravity, damping, the step and time, the radii's range and the sort schedule.
template <class ExecSpace, class P>
template <class Self, class Archive>
void Simulation<ExecSpace, P>::run_fields(Self& s, Archive& ar) {
  ar("table_law", s.table_.law);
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
}

template <class ExecSpace, class P>
template <class Self, class Archive>
void Simulation<ExecSpace, P>::checkpoint_fields(Self& s, Archive& ar) {
  precision_field(ar);
  auto& p = s.particles_;
  ar("n", p.n);
  for_each_particle_field(ar, p); // ar("x", p.x), ... in the list's order

  auto& nb = s.neighbors_;
  ar("nb_offset", nb.cur.offset);
  ar("nb_count", nb.cur.count);
  ar("nb_neighbors", nb.cur.neighbors);
  ar("nb_shear", nb.cur.shear);
  ar("nb_spring", nb.cur.spring);
  ar("nb_image", nb.cur.image);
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

  run_fields(s, ar);
  ar("sorts", s.sorts_);
  ar("layout_version", s.layout_version_);
  ar("loads_valid", s.loads_valid_);
}

template <class ExecSpace, class P>
template <class Self, class Archive>
void Simulation<ExecSpace, P>::whole_fields(Self& s, WholeState& whole, Archive& ar) {
  precision_field(ar);
  auto& p = whole.particles;
  ar("n", p.n);
  for_each_particle_field(ar, p);
  ar("wall_shear", whole.wall_shear);
  ar("wall_spring", whole.wall_spring);
  ar("wall_load", whole.wall_load);
  ar("wall_touch", whole.wall_touch);
  ar("hist_offset", whole.records.offset);
  ar("hist_partner", whole.records.partner);
  ar("hist_shear", whole.records.shear);
  ar("hist_spring", whole.records.spring);
  ar("nb_skin", s.neighbors_.skin);
  ar("nb_builds", s.neighbors_.builds);
  ar("walls", s.walls_);
  run_fields(s, ar);
  // Not sorts_ or layout_version_: each rank counts its own (the reader keeps counting its own).
  ar("loads_valid", s.loads_valid_);
}

template <class ExecSpace, class P>
typename Simulation<ExecSpace, P>::WholeState Simulation<ExecSpace, P>::whole_state() const {
  Kokkos::fence();
  const int n = particles_.n, nw = walls_.n;
  const bool roll = wall_spring_.extent(0) > 0;
  // Per particle: id, touch mask, then per wall shear[3], spring[3] (with rolling), load[4];
  // every value exact in a double.
  const int width = 2 + nw * (roll ? 10 : 7);
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.id);
  const auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_shear_);
  const auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_spring_);
  const auto ld = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_load_);
  const auto touch = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_touch_);
  const bool loads = wall_load_.extent(0) == static_cast<size_t>(n);
  std::vector<double> mine;
  mine.reserve(static_cast<size_t>(n) * width);
  for (int i = 0; i < n; ++i) {
    mine.push_back(id(i));
    mine.push_back(touch(i));
    for (int w = 0; w < nw; ++w) {
      for (int d = 0; d < 3; ++d)
        mine.push_back(sh(i, w, d));
      if (roll)
        for (int d = 0; d < 3; ++d)
          mine.push_back(sp(i, w, d));
      for (int d = 0; d < 4; ++d)
        mine.push_back(loads ? static_cast<double>(ld(i, w, d)) : 0.0);
    }
  }
  // Records: (id, partner id, shear[3], spring[3]) of every list slot, seen from each particle.
  constexpr int rw = 8;
  std::vector<double> rec;
  const bool listed =
      neighbors_.builds > 0 && neighbors_.cur.count.extent(0) == static_cast<size_t>(n + n_ghost_);
  if (listed) {
    const auto h = link_ ? extract_histories(neighbors_, row_key_, n, space_)
                         : extract_histories(neighbors_, particles_.id, n, space_);
    const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.offset);
    const auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.partner);
    const auto hs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.shear);
    const auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.spring);
    const bool hroll = hp.extent(0) == partner.extent(0);
    for (int i = 0; i < n; ++i)
      for (int k = off(i); k < off(i + 1); ++k) {
        rec.insert(rec.end(), {static_cast<double>(id(i)), static_cast<double>(partner(k))});
        for (int d = 0; d < 3; ++d)
          rec.push_back(hs(k, d));
        for (int d = 0; d < 3; ++d)
          rec.push_back(hroll ? static_cast<double>(hp(k, d)) : 0.0);
      }
  }
  const std::vector<double> rows = link_ ? link_->all_rows(mine, width) : mine;
  std::vector<double> recs = link_ ? link_->all_rows(rec, rw) : rec;
  const int total = static_cast<int>(rows.size() / width);
  std::vector<int> order(total);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return rows[a * width] < rows[b * width]; });

  WholeState out;
  if (link_) {
    out.particles = link_->gather_particles(particles_); // in id order
  } else {
    Kokkos::View<int*, device_type> perm("whole_order", n);
    const auto perm_h = Kokkos::create_mirror_view(perm);
    for (int k = 0; k < n; ++k)
      perm_h(k) = order[k];
    Kokkos::deep_copy(perm, perm_h);
    out.particles = gather_particles(particles_, perm, space_, "rolldem::whole_order");
  }
  out.wall_shear = decltype(out.wall_shear)("wall_shear", total, nw);
  out.wall_spring = decltype(out.wall_spring)("wall_spring", roll ? total : 0, nw);
  out.wall_load = decltype(out.wall_load)("wall_load", total, nw);
  out.wall_touch = decltype(out.wall_touch)("wall_touch", total);
  auto osh = Kokkos::create_mirror_view(out.wall_shear);
  auto osp = Kokkos::create_mirror_view(out.wall_spring);
  auto old = Kokkos::create_mirror_view(out.wall_load);
  auto otouch = Kokkos::create_mirror_view(out.wall_touch);
  std::vector<int> position(n_ids_, -1); // of each id in the whole state
  for (int k = 0; k < total; ++k) {
    const double* a = rows.data() + static_cast<size_t>(order[k]) * width;
    position[static_cast<int>(a[0])] = k;
    otouch(k) = static_cast<unsigned>(a[1]);
    const double* c = a + 2;
    for (int w = 0; w < nw; ++w) {
      for (int d = 0; d < 3; ++d)
        osh(k, w, d) = static_cast<F>(*c++);
      if (roll)
        for (int d = 0; d < 3; ++d)
          osp(k, w, d) = static_cast<F>(*c++);
      for (int d = 0; d < 4; ++d)
        old(k, w, d) = static_cast<real>(*c++);
    }
  }
  Kokkos::deep_copy(out.wall_shear, osh);
  Kokkos::deep_copy(out.wall_spring, osp);
  Kokkos::deep_copy(out.wall_load, old);
  Kokkos::deep_copy(out.wall_touch, otouch);

  // Records sorted by (particle, partner): CSR rows in the state's order.
  const int n_rec = static_cast<int>(recs.size() / rw);
  std::vector<int> rorder(n_rec);
  std::iota(rorder.begin(), rorder.end(), 0);
  std::sort(rorder.begin(), rorder.end(), [&](int a, int b) {
    const double *x = recs.data() + static_cast<size_t>(a) * rw,
                 *y = recs.data() + static_cast<size_t>(b) * rw;
    return x[0] < y[0] || (x[0] == y[0] && x[1] < y[1]);
  });
  auto& h = out.records;
  h.n = total;
  h.offset = Kokkos::View<int*, device_type>("hist_offset", total + 1);
  history_detail::allocate_records(h, n_rec, neighbors_.rolling_history);
  auto hoff = Kokkos::create_mirror_view(h.offset);
  auto hpartner = Kokkos::create_mirror_view(h.partner);
  auto hshear = Kokkos::create_mirror_view(h.shear);
  auto hspring = Kokkos::create_mirror_view(h.spring);
  for (int k = 0; k <= total; ++k)
    hoff(k) = 0;
  for (int q = 0; q < n_rec; ++q) {
    const double* a = recs.data() + static_cast<size_t>(rorder[q]) * rw;
    ++hoff(position[static_cast<int>(a[0])] + 1);
    hpartner(q) = static_cast<int>(a[1]);
    for (int d = 0; d < 3; ++d) {
      hshear(q, d) = static_cast<F>(a[2 + d]);
      if (hspring.extent(0) > 0)
        hspring(q, d) = static_cast<F>(a[5 + d]);
    }
  }
  for (int k = 0; k < total; ++k)
    hoff(k + 1) += hoff(k);
  Kokkos::deep_copy(h.offset, hoff);
  Kokkos::deep_copy(h.partner, hpartner);
  Kokkos::deep_copy(h.shear, hshear);
  Kokkos::deep_copy(h.spring, hspring);
  return out;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::write_whole_checkpoint(std::ostream& out) const {
  WholeState whole = whole_state(); // collective with a link: before anything can fail
  checkpoint::Writer w(out);
  w.put_string(detail::kWholeMagic);
  w.put(detail::kWholeVersion);
  const std::uint64_t scene_sizes[3] = {static_cast<std::uint64_t>(n_ids_),
                                        static_cast<std::uint64_t>(n_materials_),
                                        static_cast<std::uint64_t>(walls_.n)};
  w("scene_sizes", scene_sizes);
  whole_fields(*this, whole, w);
  if (!out)
    throw checkpoint::Error("checkpoint: error writing the simulation state");
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::check_scene_sizes(checkpoint::Reader& r) const {
  std::uint64_t sizes[3];
  r("scene_sizes", sizes);
  const std::uint64_t n_ids = n_ids_, n_mat = n_materials_, n_walls = walls_.n;
  if (sizes[0] != n_ids || sizes[1] != n_mat || sizes[2] != n_walls)
    throw checkpoint::Error("checkpoint: written for a scene of " + std::to_string(sizes[0]) +
                            " particles, " + std::to_string(sizes[1]) + " materials and " +
                            std::to_string(sizes[2]) + " walls; this scene has " +
                            std::to_string(n_ids) + ", " + std::to_string(n_mat) + " and " +
                            std::to_string(n_walls));
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::read_whole_checkpoint(checkpoint::Reader& r) {
  if (const auto v = r.get<std::uint32_t>(); v != detail::kWholeVersion)
    throw checkpoint::Error("checkpoint: whole state version " + std::to_string(v) +
                            ", this rolldem reads version " +
                            std::to_string(detail::kWholeVersion));
  check_scene_sizes(r);
  Simulation next(*this);
  WholeState whole;
  whole_fields(next, whole, r);
  const auto fail = [](const std::string& why) { throw checkpoint::Error("checkpoint: " + why); };
  const auto& p = whole.particles;
  const auto n = static_cast<size_t>(p.n);
  const auto nw = static_cast<size_t>(walls_.n);
  bool rows_ok = p.n >= 0 && p.n <= n_ids_;
  for_each_particle_field([&](const char*, const auto& v) { rows_ok &= v.extent(0) == n; }, p);
  if (!rows_ok)
    fail("particle arrays do not all hold n = " + std::to_string(p.n) + " particles");
  if (next.walls_.n != walls_.n)
    fail("the checkpoint has " + std::to_string(next.walls_.n) + " walls, the scene " +
         std::to_string(walls_.n));
  if (whole.wall_shear.extent(0) != n || whole.wall_shear.extent(1) != nw ||
      whole.wall_load.extent(0) != n || whole.wall_load.extent(1) != nw ||
      whole.wall_touch.extent(0) != n ||
      (whole.wall_spring.extent(0) != 0 && whole.wall_spring.extent(0) != n) ||
      whole.wall_spring.extent(1) != nw)
    fail("the wall histories do not match the particles");
  if (next.table_.n_materials != n_materials_ ||
      next.table_.pairs.size() != static_cast<size_t>(n_materials_) * n_materials_)
    fail("the contact table does not match the scene's " + std::to_string(n_materials_) +
         " materials");
  for (int w = 0; w < next.walls_.n; ++w) // the kernels index the table with them
    if (next.walls_.w[w].material < 0 || next.walls_.w[w].material >= n_materials_)
      fail("wall " + std::to_string(w) + " has a material outside the scene");
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
  const auto mat = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.material);
  for (size_t i = 0; i < n; ++i)
    if (id(i) < 0 || id(i) >= n_ids_ || (i > 0 && id(i) <= id(i - 1)) || mat(i) < 0 ||
        mat(i) >= n_materials_)
      fail("particle " + std::to_string(i) +
           " has an id or material outside the scene, or ids are not ascending");
  auto& h = whole.records;
  const size_t m = h.partner.extent(0);
  if (h.offset.extent(0) != n + 1 || h.shear.extent(0) != m ||
      (h.spring.extent(0) != 0 && h.spring.extent(0) != m))
    fail("the contact histories do not match the particles");
  const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.offset);
  const auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.partner);
  bool ok = off(0) == 0 && static_cast<size_t>(off(n)) == m;
  for (size_t i = 0; ok && i < n; ++i) {
    ok = off(i + 1) >= off(i);
    for (int k = off(i); ok && k < off(i + 1); ++k)
      ok = partner(k) >= 0 && partner(k) < n_ids_ && partner(k) != id(i) &&
           (k == off(i) || partner(k) > partner(k - 1));
  }
  if (!ok)
    fail("the contact histories' records are inconsistent");
  h.n = p.n;
  next.restore(whole);
  *this = next;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::restore(const WholeState& whole) {
  particles_ = whole.particles;
  wall_shear_ = whole.wall_shear;
  wall_load_ = whole.wall_load;
  wall_touch_ = whole.wall_touch;
  wall_near_ = decltype(wall_near_)(); // every wall, until the build marks the near ones
  n_ghost_ = 0;
  pair_state_fresh_ = false; // the next step opens from the particle fields
  ++layout_version_;
  upload_contact_table();
  pick_kernels();
  neighbors_.rolling_history = features_.cdt || features_.epsd;
  wall_spring_ = whole.wall_spring;
  allocate_wall_history(); // wall_near_ (and a spring View of the right extent)
  walls_at_build_ = walls_;
  const long builds = neighbors_.builds;
  neighbors_.invalidate(); // a list built afresh: its histories come from the records
  if (link_) {
    link_->restart(whole.records); // the migration keeps this rank's particles and records
    rebuild_neighbors(false);
    loads_valid_ = false; // the loads are scratch the migration does not carry: the next
                          // recording step fills them
  } else {
    // No sort in this build: the records are in the rows' order (the next build sorts if due).
    const long sort_step = last_sort_step_;
    last_sort_step_ = steps_;
    rebuild_neighbors(false);
    last_sort_step_ = sort_step;
    attach_histories(neighbors_, particles_.id, particles_.n, whole.records, space_);
  }
  neighbors_.builds = builds + 1;
  restored_whole_ = true;
}

template <class ExecSpace, class P>
void Simulation<ExecSpace, P>::write_checkpoint(std::ostream& out) const {
  if (link_) { // a sub-domain's rows are not the system's: the whole form, any rank count
    write_whole_checkpoint(out);
    return;
  }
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
  checkpoint::Reader r(in);
  const std::string magic = r.get_string();
  if (magic == detail::kWholeMagic) {
    read_whole_checkpoint(r);
    return;
  }
  if (magic != detail::kSimulationMagic)
    throw checkpoint::Error("checkpoint: no simulation state where one was expected");
  if (const auto v = r.get<std::uint32_t>(); v != detail::kSimulationVersion)
    throw checkpoint::Error("checkpoint: simulation state version " + std::to_string(v) +
                            ", this rolldem reads version " +
                            std::to_string(detail::kSimulationVersion));
  check_scene_sizes(r);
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
  for (int w = 0; w < next.walls_.n; ++w) // the kernels index the table with them
    if (next.walls_.w[w].material < 0 || next.walls_.w[w].material >= n_materials_)
      fail("wall " + std::to_string(w) + " has a material outside the scene");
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
  if (link_) { // one rank's state read on several: its whole form, this rank's share of it
    next.link_.reset();
    next.n_ghost_ = 0;
    const WholeState whole = next.whole_state();
    next.link_ = link_;
    next.restore(whole);
  }
  *this = next;
}

} // namespace rolldem
