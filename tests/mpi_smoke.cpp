// The MPI layer's smoke test, under `mpirun -np N` (tests/test_mpi_smoke.sh): every rank makes
// the same test pile (tests/pile.hpp), decomposes it over the N ranks, keeps the particles it
// owns, builds its ghost plan, packs (x, y, z, id) rows by Kokkos kernels and exchanges them with
// its neighbours over MPI; then checks that what it received is exactly the particles of the
// other ranks within the interaction range of its sub-domain, with their positions bit for bit,
// and that every particle is owned once. Then every particle moves by up to half the interaction
// range and the leavers migrate over MPI with every field of the particle field list: each rank
// must then hold exactly the particles whose centre is in its sub-domain, every field bit for bit,
// and the count is conserved. Rank 0 prints the grid and lines per rank:
//   rank 0: owned 1152, ghosts 192, neighbours 1
//   migration: rank 0: left 9, arrived 11, owned 1154
// Exit 0 when every rank passed, 1 when one failed, 2 when the decomposition is refused
// (`--grid NX NY NZ` gives [parallel] ranks_grid, `--range R` another interaction range).
#include "parallel/decomposition.hpp"
#include "parallel/ghost_plan.hpp"
#include "parallel/migration.hpp"
#include "parallel/mpi_context.hpp"
#include "pile.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <set>
#include <string>

using namespace rolldem::parallel;

namespace {

using Exec = Kokkos::DefaultExecutionSpace;
using Device = Kokkos::Device<Exec, Exec::memory_space>;
using Particles = rolldem::ParticleViews<Device, rolldem::DoublePrecision>;

// Every field but x and id of particle `id` (field f, component c), not exact in float.
double value(int id, int f, int c) {
  return id * 64.0 + f * 4.0 + c + 0.1;
}

struct MigrationCounts {
  long left = 0, arrived = 0, owned = 0;
  bool ok = true;
};

// Every particle moved (the same moves on every rank), the rank's
// particles (owned before the moves, every field set) migrated over MPI; then the rank must hold
// exactly the particles whose centre is now in its sub-domain, every field bit for bit.
MigrationCounts migrate(const rolldem::test::Pile& pile, const Decomposition& d, int rank) {
  std::vector<std::array<double, 3>> moved = pile.x;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  // Up to half the interaction range along each axis: far more than half the skin, so many
  // cross a cut, and still within the adjacent sub-domains (none is thinner than the range).
  const double step = 0.5 * d.range();
  for (auto& c : moved)
    for (int a = 0; a < 3; ++a)
      c[a] += step * u(rng);
  std::vector<int> ids;
  for (int i = 0; i < pile.size(); ++i)
    if (d.owner(pile.x[i]) == rank)
      ids.push_back(i);
  Particles p(static_cast<int>(ids.size()));
  auto h = p.create_mirror_view();
  for (std::size_t m = 0; m < ids.size(); ++m) {
    int f = 0;
    rolldem::for_each_particle_field(
        [&](const char*, auto& v) {
          using V = std::decay_t<decltype(v)>;
          const int field = f++;
          if constexpr (V::rank == 1)
            v(m) = static_cast<typename V::value_type>(value(ids[m], field, 0));
          else
            for (int c = 0; c < static_cast<int>(v.extent(1)); ++c)
              v(m, c) = static_cast<typename V::value_type>(value(ids[m], field, c));
        },
        h);
    for (int a = 0; a < 3; ++a)
      h.x(m, a) = moved[ids[m]][a];
    h.id(m) = ids[m];
  }
  rolldem::for_each_particle_field(
      [](const char*, auto& v, const auto& m) { Kokkos::deep_copy(v, m); }, p, h);

  const auto plan = make_migration_plan(d, rank, p.x, p.n, Exec());
  const int width = particle_row_width(p);
  Kokkos::View<double**, Kokkos::LayoutRight, Device> send("send", plan.offset.back(), width);
  for (std::size_t k = 0; k < plan.neighbors.size(); ++k)
    pack_particles(
        p, plan.rows_for(k),
        Kokkos::subview(send, Kokkos::make_pair(plan.offset[k], plan.offset[k + 1]), Kokkos::ALL),
        Exec());
  Exec().fence();
  const auto send_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), send);
  ReceivedRows got = exchange_rows(plan.neighbors, plan.offset, send_h.data(), width);
  std::vector<Kokkos::View<double**, Kokkos::LayoutRight, Device>> received;
  for (std::size_t k = 0; k < plan.neighbors.size(); ++k) {
    const int count = got.offset[k + 1] - got.offset[k];
    Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::HostSpace,
                 Kokkos::MemoryTraits<Kokkos::Unmanaged>>
        rows(got.rows.data() + static_cast<std::size_t>(got.offset[k]) * width, count, width);
    received.emplace_back("received", count, width);
    Kokkos::deep_copy(received.back(), rows);
  }
  const Particles after = assemble_particles(p, plan.stay, received, Exec());

  MigrationCounts out;
  out.left = plan.offset.back();
  out.arrived = got.offset.back();
  out.owned = after.n;
  std::set<int> expect, have;
  for (int i = 0; i < pile.size(); ++i)
    if (d.owner(moved[i]) == rank)
      expect.insert(i);
  auto a = after.create_mirror_view();
  rolldem::for_each_particle_field(
      [](const char*, auto& m, const auto& v) { Kokkos::deep_copy(m, v); }, a, after);
  for (int m = 0; m < a.n; ++m) {
    const int id = a.id(m);
    out.ok &= id >= 0 && id < pile.size() && have.insert(id).second;
    if (!(id >= 0 && id < pile.size()))
      continue;
    for (int c = 0; c < 3; ++c)
      out.ok &= a.x(m, c) == moved[id][c];
    int f = 0;
    rolldem::for_each_particle_field(
        [&](const char* name, const auto& v) {
          using V = std::decay_t<decltype(v)>;
          const int field = f++;
          if (std::string(name) == "x" || std::string(name) == "id")
            return;
          if constexpr (V::rank == 1)
            out.ok &= v(m) == static_cast<typename V::value_type>(value(id, field, 0));
          else
            for (int c = 0; c < static_cast<int>(v.extent(1)); ++c)
              out.ok &= v(m, c) == static_cast<typename V::value_type>(value(id, field, c));
        },
        a);
  }
  out.ok &= have == expect;
  if (!out.ok)
    std::fprintf(stderr,
                 "rank %d: after the migration %d particles, expected %zu (or a field "
                 "differs)\n",
                 rank, a.n, expect.size());
  return out;
}

} // namespace

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  Kokkos::ScopeGuard kokkos(argc, argv);
  const int rank = mpi.rank(), size = mpi.size();
  const rolldem::test::Pile pile = rolldem::test::make_pile(24, 12, 8);

  DecompositionRequest request;
  request.lo = pile.lo;
  request.hi = pile.hi;
  request.ranks = size;
  request.range = pile.range();
  request.gravity = {0, 0, -9.81};
  for (int a = 1; a < argc; ++a)
    if (std::strcmp(argv[a], "--grid") == 0 && a + 3 < argc) {
      request.grid = Int3{std::atoi(argv[a + 1]), std::atoi(argv[a + 2]), std::atoi(argv[a + 3])};
      request.grid_where = "--grid";
      a += 3;
    } else if (std::strcmp(argv[a], "--range") == 0 && a + 1 < argc) {
      request.range = std::atof(argv[++a]); // a wider interaction range than the pile's
    }
  std::optional<Decomposition> d;
  try {
    d = Decomposition::make(request);
  } catch (const DecompositionError& e) {
    // Every rank sees the same request, so every rank refuses it, before any exchange.
    if (rank == 0)
      std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }

  using Mem = Exec::memory_space;
  std::vector<int> ids;
  for (int i = 0; i < pile.size(); ++i)
    if (d->owner(pile.x[i]) == rank)
      ids.push_back(i);
  const int n = static_cast<int>(ids.size());
  // A row per owned particle: x, y, z and the global id (exact in a double).
  Kokkos::View<double* [4], Kokkos::LayoutRight, Mem> rows("rows", n);
  auto h = Kokkos::create_mirror_view(rows);
  for (int m = 0; m < n; ++m) {
    for (int a = 0; a < 3; ++a)
      h(m, a) = pile.x[ids[m]][a];
    h(m, 3) = ids[m];
  }
  Kokkos::deep_copy(rows, h);
  const auto x = Kokkos::subview(rows, Kokkos::ALL, Kokkos::make_pair(0, 3));
  const auto plan = make_ghost_plan(*d, rank, x, n, Exec());
  Kokkos::View<double**, Kokkos::LayoutRight, Mem> send("send", plan.total(), 4);
  for (std::size_t k = 0; k < plan.neighbors.size(); ++k)
    pack_rows(
        rows, plan.rows_for(k),
        Kokkos::subview(send, Kokkos::make_pair(plan.offset[k], plan.offset[k + 1]), Kokkos::ALL),
        0, Exec());
  Exec().fence();
  const auto send_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), send);
  const ReceivedRows got = exchange_rows(plan.neighbors, plan.offset, send_h.data(), 4);

  // What this rank needs: the particles of every other rank within range of its sub-domain.
  const SubDomain box = d->bounds(rank);
  std::set<int> expect, received;
  for (int i = 0; i < pile.size(); ++i)
    if (d->owner(pile.x[i]) != rank && box.distance2(pile.x[i]) < d->range() * d->range())
      expect.insert(i);
  bool ok = true;
  const int n_ghosts = got.offset.back();
  for (int g = 0; g < n_ghosts; ++g) {
    const double* r = &got.rows[static_cast<std::size_t>(g) * 4];
    const int id = static_cast<int>(r[3]);
    ok &= id >= 0 && id < pile.size() && received.insert(id).second;
    if (id >= 0 && id < pile.size())
      for (int a = 0; a < 3; ++a)
        ok &= r[a] == pile.x[id][a];
  }
  ok &= received == expect;
  if (!ok)
    std::fprintf(stderr, "rank %d: received %d ghosts, expected %zu (or a position differs)\n",
                 rank, n_ghosts, expect.size());

  const std::vector<long> owned = gather_all(n), ghosts = gather_all(n_ghosts),
                          neighbors = gather_all(static_cast<long>(plan.neighbors.size()));
  const MigrationCounts mig = migrate(pile, *d, rank);
  const std::vector<long> left = gather_all(mig.left), arrived = gather_all(mig.arrived),
                          owned_after = gather_all(mig.owned);
  const long failed = sum_over_ranks(ok && mig.ok ? 0 : 1);
  long total = 0, total_after = 0;
  for (int r = 0; r < size; ++r) {
    total += owned[r];
    total_after += owned_after[r];
  }
  if (rank == 0) {
    std::printf("grid %s, %d particles, interaction range %.6g m\n", grid_text(d->grid()).c_str(),
                pile.size(), d->range());
    for (int r = 0; r < size; ++r)
      std::printf("rank %d: owned %ld, ghosts %ld, neighbours %ld\n", r, owned[r], ghosts[r],
                  neighbors[r]);
    for (int r = 0; r < size; ++r)
      std::printf("migration: rank %d: left %ld, arrived %ld, owned %ld\n", r, left[r], arrived[r],
                  owned_after[r]);
    if (total != pile.size() || total_after != pile.size())
      std::printf("owned %ld then %ld particles in all, not %d\n", total, total_after, pile.size());
  }
  const bool passed = failed == 0 && total == pile.size() && total_after == pile.size();
  if (rank == 0)
    std::printf("%s\n", passed ? "ok" : "FAILED");
  return passed ? 0 : 1;
}
