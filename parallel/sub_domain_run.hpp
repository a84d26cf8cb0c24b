//! One rank's side of a decomposed run (docs/mpi.md): the SubDomainLink a Simulation calls
//! (kernels/sub_domain_link.hpp), over a Communicator (MPI in a run, parallel/mpi_context.hpp).
//! Migration at every list build (every particle field, its pair-state row, its wall histories
//! and its contact-history records by partner id), the ghost plan and rows of the build, the
//! ghost update of every step, the histories attached to the new list, the reductions and the
//! gather of the outputs.
//!
//! Buffers are packed and unpacked by Kokkos kernels in the Simulation's memory space; on host
//! backends the messages are sent from and received into those buffers directly.
#pragma once
#include "kernels/pair_histories.hpp"
#include "kernels/simulation_config.hpp"
#include "kernels/spatial_sort.hpp"
#include "kernels/sub_domain_link.hpp"
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/ghost_plan.hpp"
#include "parallel/migration.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace rolldem::parallel {

//! The decomposition of a system for `ranks` ranks: over the particles' bounding box, with the
//! interaction range of the widest skin the run will use (skin_fraction of the smallest radius).
inline Decomposition decompose(const SimulationConfig& c, int ranks, std::optional<Int3> grid,
                               double skin_fraction, const std::string& grid_where = "") {
  DecompositionRequest q;
  q.ranks = ranks;
  q.grid = grid;
  if (!grid_where.empty())
    q.grid_where = grid_where;
  double r_min = 1e300, r_max = 0;
  for (int i = 0; i < c.particles.size(); ++i) {
    r_min = std::min(r_min, c.particles.radius[i]);
    r_max = std::max(r_max, c.particles.radius[i]);
    for (int a = 0; a < 3; ++a) {
      const double x = c.particles.position[i][a];
      q.lo[a] = i == 0 ? x : std::min(q.lo[a], x);
      q.hi[a] = i == 0 ? x : std::max(q.hi[a], x);
    }
  }
  for (int a = 0; a < 3; ++a) // a periodic axis: the periodic box, whose faces wrap
    if (c.box.along(a)) {
      q.periodic[a] = true;
      q.lo[a] = c.box.lo[a];
      q.hi[a] = c.box.lo[a] + c.box.length[a];
    }
  q.range = c.particles.size() > 0 ? 2 * r_max + skin_fraction * r_min : 0;
  q.gravity = {c.gravity.x, c.gravity.y, c.gravity.z};
  return Decomposition::make(q);
}

//! A rank's load at the last list build: what the load-balance report prints.
struct RankLoad {
  long owned = 0, ghosts = 0, contacts = 0;
};

template <class ExecSpace, class P>
class SubDomainRun final : public SubDomainLink<ExecSpace, P> {
public:
  using Base = SubDomainLink<ExecSpace, P>;
  using Rows = typename Base::Rows;
  using device_type = typename Base::device_type;
  using S = typename P::state;
  using F = typename P::force;
  using Buffer = Kokkos::View<double**, Kokkos::LayoutRight, device_type>;
  using HostBuffer = Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::HostSpace>;
  using Index = Kokkos::View<int*, device_type>;
  static constexpr int kStateWidth = pair_state::kWidth;
  static constexpr int kGhostWidth = kStateWidth + 2; // the row, material, global id
  static constexpr int kRecordWidth = 7;              // partner id, shear[3], spring[3]

  SubDomainRun(Communicator& comm, Decomposition d) : comm_(comm), d_(std::move(d)) {}

  const Decomposition& decomposition() const { return d_; }
  //! Every rank's load at the last build (owned particles, ghost rows) and `contacts` (the
  //! caller's count of this rank's contacts), in rank order; collective.
  std::vector<RankLoad> loads(long contacts) {
    std::vector<RankLoad> out(static_cast<std::size_t>(comm_.size()));
    const auto owned = comm_.all_values(owned_), ghosts = comm_.all_values(ghosts_),
               touching = comm_.all_values(contacts);
    for (std::size_t r = 0; r < out.size(); ++r)
      out[r] = {owned[r], ghosts[r], touching[r]};
    return out;
  }
  //! Rebalance at a list build when the most loaded rank owns more than (1 + tolerance) times
  //! the mean (0: never): the cut planes move toward the particles' quantiles
  //! (Decomposition::rebalanced), then the migration of that build moves the particles.
  void set_rebalance(double tolerance) { rebalance_above_ = tolerance; }
  long rebalances() const { return rebalances_; }
  long migrations() const { return migrations_; }
  long arrived() const { return arrived_; }

  real max_over_ranks(real local) override { return comm_.max(local); }
  double sum_over_ranks(double local) override { return comm_.sum(local); }
  long sum_over_ranks(long local) override { return comm_.sum(local); }

  std::vector<ParticleState> gather(const std::vector<ParticleState>& local) override {
    constexpr int w = 15; // id, material, radius, x[3], v[3], omega[3], image[3]: exact in a double
    std::vector<double> mine;
    mine.reserve(local.size() * w);
    for (const auto& q : local) {
      mine.insert(mine.end(),
                  {static_cast<double>(q.id), static_cast<double>(q.material), q.radius});
      for (const auto* a : {&q.position, &q.velocity, &q.angular_velocity})
        mine.insert(mine.end(), a->begin(), a->end());
      for (int d = 0; d < 3; ++d)
        mine.push_back(q.image[d]);
    }
    const std::vector<double> all = comm_.all_rows(mine, w);
    std::vector<ParticleState> out(all.size() / w);
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double* a = all.data() + k * w;
      auto& q = out[k];
      q.id = static_cast<int>(a[0]);
      q.material = static_cast<int>(a[1]);
      q.radius = a[2];
      for (int d = 0; d < 3; ++d) {
        q.position[d] = a[3 + d];
        q.velocity[d] = a[6 + d];
        q.angular_velocity[d] = a[9 + d];
        q.image[d] = static_cast<int>(a[12 + d]);
      }
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return out;
  }

  std::vector<double> all_rows(const std::vector<double>& mine, int width) override {
    return comm_.all_rows(mine, width);
  }

  ParticleViews<device_type, P>
  gather_particles(const ParticleViews<device_type, P>& local) override {
    ExecSpace space;
    const int width = particle_row_width(local);
    Index every_row("gather_rows", local.n);
    Kokkos::parallel_for(
        "rolldem::gather_index", Kokkos::RangePolicy<ExecSpace>(space, 0, local.n),
        KOKKOS_LAMBDA(const int i) { every_row(i) = i; });
    Buffer out(Kokkos::view_alloc(std::string("gather_send"), Kokkos::WithoutInitializing), local.n,
               width);
    pack_particles(local, every_row, out, space);
    space.fence();
    const auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    const std::vector<double> mine(out_h.data(), out_h.data() + out_h.size());
    const std::vector<double> rows = comm_.all_rows(mine, width);
    const int n = static_cast<int>(rows.size() / width);
    const Buffer in = to_device(rows, n, width, "gather_received");
    ParticleViews<device_type, P> whole;
    whole.allocate(n);
    unpack_particles(in, whole, 0, space);
    // In id order.
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), whole.id);
    Index perm("gather_order", n);
    auto perm_h = Kokkos::create_mirror_view(perm);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return id(a) < id(b); });
    for (int i = 0; i < n; ++i)
      perm_h(i) = order[i];
    Kokkos::deep_copy(perm, perm_h);
    auto sorted = rolldem::gather_particles(whole, perm, space, "rolldem::gather_order");
    space.fence();
    return sorted;
  }

  void migrate(Rows& r) override {
    ExecSpace space;
    const int n = r.particles.n;
    if (!distributed_) { // every rank holds the whole system: keep this rank's particles
      keep_own(r, space);
      distributed_ = true;
      r.n_ghost = 0;
      owned_ = r.particles.n;
      return;
    }
    // Histories of the list of the last build, by partner id (none after an invalidation).
    const bool histories = r.neighbors.builds > 0 &&
                           static_cast<int>(r.neighbors.cur.count.extent(0)) == n + r.n_ghost &&
                           static_cast<int>(r.key.extent(0)) == n + r.n_ghost;
    records_ = histories ? extract_histories(r.neighbors, r.key, n, space)
                         : ParticleHistories<device_type, F>{};
    have_records_ = histories;
    rebalance_if_due(r);
    const auto plan = make_migration_plan(d_, comm_.rank(), r.particles.x, n, space);
    const Layout lay = layout(r);
    // The leavers' rows, then their records, to each neighbour.
    const int leaving = plan.offset.back();
    Buffer out(Kokkos::view_alloc(std::string("migrate_send"), Kokkos::WithoutInitializing),
               leaving, lay.width);
    pack_particles(r.particles, plan.index, out, space);
    pack_extras(r, plan.index, out, lay, space);
    const std::vector<int> record_offset = leaver_record_offsets(plan.index);
    Buffer rec_out(Kokkos::view_alloc(std::string("migrate_records"), Kokkos::WithoutInitializing),
                   record_offset.back(), kRecordWidth);
    pack_records(plan.index, rec_out, space);
    const std::vector<int> rec_send_offset = per_neighbour(plan.offset, record_offset);
    space.fence();
    const auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    const auto rec_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec_out);
    const ReceivedRows got = comm_.exchange(plan.neighbors, plan.offset, out_h.data(), lay.width);
    const ReceivedRows got_rec =
        comm_.exchange(plan.neighbors, rec_send_offset, rec_h.data(), kRecordWidth);
    const int arrived = got.offset.back();
    const Buffer in = to_device(got.rows, arrived, lay.width, "migrate_received");
    const Buffer rec_in =
        to_device(got_rec.rows, got_rec.offset.back(), kRecordWidth, "migrate_received_records");
    // The new rows: those that stayed, then the arrivals (neighbour after neighbour).
    const int n_stay = static_cast<int>(plan.stay.extent(0));
    const std::vector<Buffer> received{in};
    r.particles = assemble_particles(r.particles, plan.stay, received, space);
    assemble_extras(r, plan.stay, in, lay, space);
    if (histories)
      records_ = assemble_records(plan.stay, in, lay, rec_in, space);
    r.n_ghost = 0;
    owned_ = n_stay + arrived;
    migrations_ += leaving;
    arrived_ += arrived;
  }

  void restart(const ParticleHistories<device_type, F>& records) override {
    distributed_ = false;
    records_ = records;
    have_records_ = true;
  }

  void permute(const Index& perm) override {
    if (have_records_)
      records_ = gather_histories(records_, perm, ExecSpace());
  }

  void make_ghosts(Rows& r) override {
    ExecSpace space;
    const int n = r.particles.n;
    plan_ = make_ghost_plan(d_, comm_.rank(), r.particles.x, n, space);
    Buffer out(Kokkos::view_alloc(std::string("ghost_send"), Kokkos::WithoutInitializing),
               plan_.total(), kGhostWidth);
    {
      const auto state = r.state;
      const auto index = plan_.index;
      const auto mat = r.particles.material, id = r.particles.id;
      Kokkos::parallel_for(
          "rolldem::ghost_pack_build", Kokkos::RangePolicy<ExecSpace>(space, 0, plan_.total()),
          KOKKOS_LAMBDA(const int m) {
            const int i = index(m);
            for (int c = 0; c < kStateWidth; ++c)
              out(m, c) = static_cast<double>(state(i, c));
            out(m, kStateWidth) = mat(i);
            out(m, kStateWidth + 1) = id(i);
          });
    }
    space.fence();
    const auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    const ReceivedRows got =
        comm_.exchange(plan_.neighbors, plan_.offset, out_h.data(), kGhostWidth);
    recv_offset_ = got.offset;
    const int g = got.offset.back();
    const Buffer in = to_device(got.rows, g, kGhostWidth, "ghost_received");
    // Owned rows as they are, then the ghosts.
    PairStateView<device_type, S> state(
        Kokkos::view_alloc(std::string("pair_state"), Kokkos::WithoutInitializing), n + g);
    Kokkos::deep_copy(space, Kokkos::subview(state, Kokkos::make_pair(0, n), Kokkos::ALL),
                      Kokkos::subview(r.state, Kokkos::make_pair(0, n), Kokkos::ALL));
    Index material(Kokkos::view_alloc(std::string("row_material"), Kokkos::WithoutInitializing),
                   n + g);
    Index key(Kokkos::view_alloc(std::string("row_key"), Kokkos::WithoutInitializing), n + g);
    const auto mat = r.particles.material, id = r.particles.id;
    Kokkos::parallel_for(
        "rolldem::ghost_rows_owned", Kokkos::RangePolicy<ExecSpace>(space, 0, n),
        KOKKOS_LAMBDA(const int i) {
          material(i) = mat(i);
          key(i) = id(i);
        });
    Kokkos::parallel_for(
        "rolldem::ghost_unpack_build", Kokkos::RangePolicy<ExecSpace>(space, 0, g),
        KOKKOS_LAMBDA(const int m) {
          for (int c = 0; c < kStateWidth; ++c)
            state(n + m, c) = static_cast<S>(in(m, c));
          material(n + m) = static_cast<int>(in(m, kStateWidth));
          key(n + m) = static_cast<int>(in(m, kStateWidth + 1));
        });
    space.fence();
    r.state = state;
    r.material = material;
    r.key = key;
    r.n_ghost = g;
    ghosts_ = g;
    send_ =
        Buffer(Kokkos::view_alloc(std::string("ghost_update_send"), Kokkos::WithoutInitializing),
               plan_.total(), kStateWidth);
    recv_ =
        Buffer(Kokkos::view_alloc(std::string("ghost_update_recv"), Kokkos::WithoutInitializing), g,
               kStateWidth);
  }

  void attach_histories(NeighborList<ExecSpace, P>& list, const Rows& r) override {
    ExecSpace space;
    const auto c = list.cur;
    const int owned = r.particles.n, total = owned + r.n_ghost;
    const bool roll = list.rolling_history && c.spring.extent(0) == c.neighbors.extent(0);
    if (!have_records_) { // a new list without history (the first build, or an invalidation)
      Kokkos::deep_copy(space, c.shear, F(0));
      if (roll)
        Kokkos::deep_copy(space, c.spring, F(0));
      have_records_ = false;
      return;
    }
    const auto h = records_;
    const bool have_spring = h.spring.extent(0) == h.partner.extent(0) && h.partner.extent(0) > 0;
    const auto key = r.key;
    Kokkos::parallel_for(
        "rolldem::history_attach_rows", Kokkos::RangePolicy<ExecSpace>(space, 0, total),
        KOKKOS_LAMBDA(const int i) {
          for (int s = c.offset(i); s < c.offset(i) + c.count(i); ++s) {
            const int j = c.neighbors(s);
            // An owned row: its records, seen from it as the slot is. A ghost row (its partner
            // owned here): the partner's record of it, seen from the other body.
            const int holder = i < owned ? i : j, want = i < owned ? key(j) : key(i);
            const F sign = i < owned ? F(1) : F(-1);
            int lo = h.offset(holder), hi = h.offset(holder + 1);
            const int end = hi;
            while (lo < hi) {
              const int mid = (lo + hi) / 2;
              if (h.partner(mid) < want)
                lo = mid + 1;
              else
                hi = mid;
            }
            const bool found = lo < end && h.partner(lo) == want;
            for (int d = 0; d < 3; ++d) {
              c.shear(s, d) = found ? sign * h.shear(lo, d) : F(0);
              if (roll)
                c.spring(s, d) = found && have_spring ? sign * h.spring(lo, d) : F(0);
            }
          }
        });
    space.fence();
    records_ = ParticleHistories<device_type, F>{};
    have_records_ = false;
  }

  //! Wall-clock seconds spent in the ghost updates of the steps (pack, exchange, unpack; fenced)
  //! and the doubles this rank sent in them: the communication a step costs.
  double ghost_seconds() const { return ghost_seconds_; }
  double ghost_doubles_sent() const { return ghost_doubles_; }
  long ghost_updates() const { return ghost_updates_; }

  void update_ghosts(Rows& r) override {
    Kokkos::Timer timer;
    update_ghost_rows(r);
    ghost_seconds_ += timer.seconds();
    ghost_doubles_ += static_cast<double>(plan_.total()) * kStateWidth;
    ++ghost_updates_;
  }

  void update_ghost_rows(Rows& r) {
    ExecSpace space;
    const int n = r.particles.n;
    const auto state = r.state;
    const auto index = plan_.index;
    const auto out = send_, in = recv_;
    Kokkos::parallel_for(
        "rolldem::ghost_pack", Kokkos::RangePolicy<ExecSpace>(space, 0, plan_.total()),
        KOKKOS_LAMBDA(const int m) {
          const int i = index(m);
          for (int c = 0; c < kStateWidth; ++c)
            out(m, c) = static_cast<double>(state(i, c));
        });
    space.fence();
    if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace,
                                             typename device_type::memory_space>::accessible) {
      comm_.exchange_known(plan_.neighbors, plan_.offset, out.data(), recv_offset_, in.data(),
                           kStateWidth);
    } else {
      auto out_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
      auto in_h = Kokkos::create_mirror_view(in);
      comm_.exchange_known(plan_.neighbors, plan_.offset, out_h.data(), recv_offset_, in_h.data(),
                           kStateWidth);
      Kokkos::deep_copy(in, in_h);
    }
    Kokkos::parallel_for(
        "rolldem::ghost_unpack", Kokkos::RangePolicy<ExecSpace>(space, 0, r.n_ghost),
        KOKKOS_LAMBDA(const int m) {
          for (int c = 0; c < kStateWidth; ++c)
            state(n + m, c) = static_cast<S>(in(m, c));
        });
    space.fence();
  }

  // The helpers below launch kernels: public, as nvcc refuses a KOKKOS_LAMBDA in a private member
  // function (CUDA's extended-lambda rules); they are not for callers.

  // A migration row: the particle fields (migration.hpp), the pair-state row, the wall shear and
  // spring histories, wall_touch and the particle's record count.
  struct Layout {
    int fields, state, shear, spring, touch, records, width;
    int walls;
    bool spring_on;
  };
  static Layout layout(const Rows& r) {
    Layout l{};
    l.walls = r.n_walls;
    l.spring_on = r.wall_spring.extent(0) > 0;
    l.fields = particle_row_width(r.particles);
    l.state = l.fields;
    l.shear = l.state + kStateWidth;
    l.spring = l.shear + 3 * l.walls;
    l.touch = l.spring + (l.spring_on ? 3 * l.walls : 0);
    l.records = l.touch + 1;
    l.width = l.records + 1;
    return l;
  }

  void pack_extras(const Rows& r, const Index& rows, const Buffer& out, const Layout l,
                   ExecSpace space) const {
    const auto state = r.state;
    const auto shear = r.wall_shear, spring = r.wall_spring;
    const auto touch = r.wall_touch;
    const auto off = records_.offset;
    const bool counted = have_records_;
    Kokkos::parallel_for(
        "rolldem::migrate_pack_rows",
        Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rows.extent(0))),
        KOKKOS_LAMBDA(const int m) {
          const int i = rows(m);
          for (int c = 0; c < kStateWidth; ++c)
            out(m, l.state + c) = static_cast<double>(state(i, c));
          for (int w = 0; w < l.walls; ++w)
            for (int d = 0; d < 3; ++d) {
              out(m, l.shear + 3 * w + d) = static_cast<double>(shear(i, w, d));
              if (l.spring_on)
                out(m, l.spring + 3 * w + d) = static_cast<double>(spring(i, w, d));
            }
          out(m, l.touch) = static_cast<double>(touch(i));
          out(m, l.records) = counted ? off(i + 1) - off(i) : 0;
        });
  }

  // The new state, wall histories and wall_touch: rows `stay`, then the arrivals of `in`.
  void assemble_extras(Rows& r, const Index& stay, const Buffer& in, const Layout l,
                       ExecSpace space) const {
    const int n_stay = static_cast<int>(stay.extent(0));
    const int n = n_stay + static_cast<int>(in.extent(0));
    auto state = gather_rows(r.state, stay, space, "rolldem::migrate_keep");
    auto shear = gather_rows(r.wall_shear, stay, space, "rolldem::migrate_keep");
    auto touch = gather_rows(r.wall_touch, stay, space, "rolldem::migrate_keep");
    auto spring = l.spring_on ? gather_rows(r.wall_spring, stay, space, "rolldem::migrate_keep")
                              : r.wall_spring;
    auto grow = [&](auto& v, int rows) {
      using V = std::decay_t<decltype(v)>;
      V bigger(Kokkos::view_alloc(std::string(v.label()), Kokkos::WithoutInitializing), rows,
               v.extent(1));
      if (n_stay > 0)
        Kokkos::deep_copy(
            space, Kokkos::subview(bigger, Kokkos::make_pair(0, n_stay), Kokkos::ALL, Kokkos::ALL),
            Kokkos::subview(v, Kokkos::make_pair(0, n_stay), Kokkos::ALL, Kokkos::ALL));
      v = bigger;
    };
    {
      PairStateView<device_type, S> s(
          Kokkos::view_alloc(std::string("pair_state"), Kokkos::WithoutInitializing), n);
      if (n_stay > 0)
        Kokkos::deep_copy(space, Kokkos::subview(s, Kokkos::make_pair(0, n_stay), Kokkos::ALL),
                          Kokkos::subview(state, Kokkos::make_pair(0, n_stay), Kokkos::ALL));
      state = s;
      Kokkos::View<unsigned*, device_type> t("wall_touch", n);
      if (n_stay > 0)
        Kokkos::deep_copy(space, Kokkos::subview(t, Kokkos::make_pair(0, n_stay)), touch);
      touch = t;
    }
    grow(shear, n);
    if (l.spring_on)
      grow(spring, n);
    Kokkos::parallel_for(
        "rolldem::migrate_unpack_rows",
        Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(in.extent(0))),
        KOKKOS_LAMBDA(const int m) {
          const int i = n_stay + m;
          for (int c = 0; c < kStateWidth; ++c)
            state(i, c) = static_cast<S>(in(m, l.state + c));
          for (int w = 0; w < l.walls; ++w)
            for (int d = 0; d < 3; ++d) {
              shear(i, w, d) = static_cast<F>(in(m, l.shear + 3 * w + d));
              if (l.spring_on)
                spring(i, w, d) = static_cast<F>(in(m, l.spring + 3 * w + d));
            }
          touch(i) = static_cast<unsigned>(in(m, l.touch));
        });
    space.fence();
    r.state = state;
    r.wall_shear = shear;
    r.wall_spring = spring;
    r.wall_touch = touch;
  }

  // Prefix sums of the leavers' record counts (host: a rebuild's few leavers).
  std::vector<int> leaver_record_offsets(const Index& rows) const {
    const int m = static_cast<int>(rows.extent(0));
    std::vector<int> out(static_cast<std::size_t>(m) + 1, 0);
    if (!have_records_)
      return out;
    const auto rows_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows);
    const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), records_.offset);
    for (int k = 0; k < m; ++k)
      out[k + 1] = out[k] + off(rows_h(k) + 1) - off(rows_h(k));
    return out;
  }

  // Per neighbour k: the first record of its first leaver.
  static std::vector<int> per_neighbour(const std::vector<int>& leaver_offset,
                                        const std::vector<int>& record_offset) {
    std::vector<int> out(leaver_offset.size());
    for (std::size_t k = 0; k < leaver_offset.size(); ++k)
      out[k] = record_offset[leaver_offset[k]];
    return out;
  }

  void pack_records(const Index& rows, const Buffer& out, ExecSpace space) const {
    if (!have_records_ || out.extent(0) == 0)
      return;
    const auto h = records_;
    const bool spring = h.spring.extent(0) == h.partner.extent(0);
    // The leavers' first records: a scan over the leavers.
    Index first("migrate_record_first", rows.extent(0));
    Kokkos::parallel_scan(
        "rolldem::migrate_record_scan",
        Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rows.extent(0))),
        KOKKOS_LAMBDA(const int m, int& sum, const bool final) {
          if (final)
            first(m) = sum;
          sum += h.offset(rows(m) + 1) - h.offset(rows(m));
        });
    Kokkos::parallel_for(
        "rolldem::migrate_pack_records",
        Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rows.extent(0))),
        KOKKOS_LAMBDA(const int m) {
          const int i = rows(m);
          for (int q = h.offset(i), o = first(m); q < h.offset(i + 1); ++q, ++o) {
            out(o, 0) = h.partner(q);
            for (int d = 0; d < 3; ++d) {
              out(o, 1 + d) = static_cast<double>(h.shear(q, d));
              out(o, 4 + d) = spring ? static_cast<double>(h.spring(q, d)) : 0.0;
            }
          }
        });
  }

  // The records of the new rows: those of `stay`, then the arrivals' (counts in their rows).
  ParticleHistories<device_type, F> assemble_records(const Index& stay, const Buffer& in,
                                                     const Layout l, const Buffer& rec_in,
                                                     ExecSpace space) const {
    const auto kept = gather_histories(records_, stay, space);
    const int n_stay = kept.n, arrived = static_cast<int>(in.extent(0));
    const bool roll = kept.spring.extent(0) == kept.partner.extent(0) && kept.partner.extent(0) > 0;
    ParticleHistories<device_type, F> out;
    out.n = n_stay + arrived;
    out.offset = Index("hist_offset", out.n + 1);
    const auto ko = kept.offset, oo = out.offset;
    const int kept_total = kept.records();
    Kokkos::parallel_for(
        "rolldem::migrate_record_offsets_kept",
        Kokkos::RangePolicy<ExecSpace>(space, 0, n_stay + 1),
        KOKKOS_LAMBDA(const int p) { oo(p) = ko(p); });
    Kokkos::parallel_scan(
        "rolldem::migrate_record_offsets_arrived",
        Kokkos::RangePolicy<ExecSpace>(space, 0, arrived),
        KOKKOS_LAMBDA(const int m, int& sum, const bool final) {
          sum += static_cast<int>(in(m, l.records));
          if (final)
            oo(n_stay + 1 + m) = kept_total + sum;
        });
    const int total = kept_total + static_cast<int>(rec_in.extent(0));
    history_detail::allocate_records(out, total, roll || rec_in.extent(0) > 0);
    const auto partner = out.partner;
    const auto shear = out.shear, spring = out.spring;
    const bool out_spring = spring.extent(0) == partner.extent(0);
    if (kept_total > 0) {
      Kokkos::deep_copy(space, Kokkos::subview(partner, Kokkos::make_pair(0, kept_total)),
                        kept.partner);
      Kokkos::deep_copy(
          space, Kokkos::subview(shear, Kokkos::make_pair(0, kept_total), Kokkos::ALL), kept.shear);
      if (roll && out_spring)
        Kokkos::deep_copy(space,
                          Kokkos::subview(spring, Kokkos::make_pair(0, kept_total), Kokkos::ALL),
                          kept.spring);
    }
    Kokkos::parallel_for(
        "rolldem::migrate_unpack_records",
        Kokkos::RangePolicy<ExecSpace>(space, 0, static_cast<int>(rec_in.extent(0))),
        KOKKOS_LAMBDA(const int q) {
          const int o = kept_total + q;
          partner(o) = static_cast<int>(rec_in(q, 0));
          for (int d = 0; d < 3; ++d) {
            shear(o, d) = static_cast<F>(rec_in(q, 1 + d));
            if (out_spring)
              spring(o, d) = static_cast<F>(rec_in(q, 4 + d));
          }
        });
    space.fence();
    return out;
  }

  // At a build, before the migration plan: new cut planes if the owned counts are out of balance
  // (collective: one gather of the counts, and of the histograms when it rebalances).
  void rebalance_if_due(const Rows& r) {
    if (!(rebalance_above_ > 0))
      return;
    const auto counts = comm_.all_values(static_cast<long>(r.particles.n));
    long most = 0, total = 0;
    for (const long c : counts) {
      most = std::max(most, c);
      total += c;
    }
    if (total == 0 || static_cast<double>(most) * static_cast<double>(counts.size()) <=
                          (1 + rebalance_above_) * static_cast<double>(total))
      return;
    constexpr int kBins = 512;
    AxisHistograms h;
    h.lo = d_.box_lo();
    h.hi = d_.box_hi();
    std::vector<int> cut_axes;
    for (int a = 0; a < 3; ++a)
      if (d_.grid()[a] > 1) {
        h.bins[a].assign(kBins, 0.0);
        cut_axes.push_back(a);
      }
    const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), r.particles.x);
    for (int i = 0; i < r.particles.n; ++i)
      for (const int a : cut_axes)
        h.bins[a][h.bin(a, static_cast<double>(x(i, a)))] += 1;
    std::vector<double> mine;
    for (const int a : cut_axes)
      mine.insert(mine.end(), h.bins[a].begin(), h.bins[a].end());
    const int width = static_cast<int>(mine.size());
    const std::vector<double> all = comm_.all_rows(mine, width);
    for (const int a : cut_axes)
      std::fill(h.bins[a].begin(), h.bins[a].end(), 0.0);
    for (std::size_t row = 0; row < all.size(); row += width) {
      std::size_t k = row;
      for (const int a : cut_axes)
        for (double& b : h.bins[a])
          b += all[k++];
    }
    d_ = d_.rebalanced(h);
    ++rebalances_;
  }

  // The first migration: the rows whose centre is in this rank's sub-domain (every rank held
  // every particle; nothing is sent).
  void keep_own(Rows& r, ExecSpace space) {
    const int n = r.particles.n;
    const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), r.particles.x);
    std::vector<int> keep;
    for (int i = 0; i < n; ++i)
      if (d_.owner({static_cast<double>(x(i, 0)), static_cast<double>(x(i, 1)),
                    static_cast<double>(x(i, 2))}) == comm_.rank())
        keep.push_back(i);
    Index rows(Kokkos::view_alloc(std::string("keep_own"), Kokkos::WithoutInitializing),
               keep.size());
    auto rows_h = Kokkos::create_mirror_view(rows);
    for (std::size_t k = 0; k < keep.size(); ++k)
      rows_h(k) = keep[k];
    Kokkos::deep_copy(rows, rows_h);
    r.particles = rolldem::gather_particles(r.particles, rows, space, "rolldem::keep_own");
    r.state = gather_rows(r.state, rows, space, "rolldem::keep_own");
    r.wall_shear = gather_rows(r.wall_shear, rows, space, "rolldem::keep_own");
    if (r.wall_spring.extent(0) > 0)
      r.wall_spring = gather_rows(r.wall_spring, rows, space, "rolldem::keep_own");
    r.wall_touch = gather_rows(r.wall_touch, rows, space, "rolldem::keep_own");
    if (have_records_) // restarted from a whole state: its records follow the kept rows
      records_ = gather_histories(records_, rows, space);
    space.fence();
  }

  Buffer to_device(const std::vector<double>& rows, int count, int width, const char* label) const {
    Buffer b(Kokkos::view_alloc(std::string(label), Kokkos::WithoutInitializing), count, width);
    const HostBuffer h(const_cast<double*>(rows.data()), count, width);
    Kokkos::deep_copy(b, h);
    return b;
  }

private:
  Communicator& comm_;
  Decomposition d_;
  bool distributed_ = false;
  GhostPlan<device_type> plan_;
  std::vector<int> recv_offset_{0};
  Buffer send_, recv_;
  ParticleHistories<device_type, F> records_;
  bool have_records_ = false;
  long owned_ = 0, ghosts_ = 0, migrations_ = 0, arrived_ = 0, ghost_updates_ = 0;
  double rebalance_above_ = 0;
  long rebalances_ = 0;
  double ghost_seconds_ = 0, ghost_doubles_ = 0;
};

} // namespace rolldem::parallel
