// The MPI layer's smoke test, under `mpirun -np N` (tests/test_mpi_smoke.sh): every rank makes
// the same test pile (tests/pile.hpp), decomposes it over the N ranks, keeps the particles it
// owns, builds its ghost plan, packs (x, y, z, id) rows by Kokkos kernels and exchanges them with
// its neighbours over MPI; then checks that what it received is exactly the particles of the
// other ranks within the interaction range of its sub-domain, with their positions bit for bit,
// and that every particle is owned once. Rank 0 prints the grid and one line per rank:
//   rank 0: owned 1152, ghosts 192, neighbours 1
// Exit 0 when every rank passed, 1 when one failed, 2 when the decomposition is refused
// (`--grid NX NY NZ` gives [parallel] ranks_grid, `--range R` another interaction range).
#include "parallel/decomposition.hpp"
#include "parallel/ghost_plan.hpp"
#include "parallel/mpi_context.hpp"
#include "pile.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

using namespace rolldem::parallel;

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

  using Exec = Kokkos::DefaultExecutionSpace;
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
  const long failed = sum_over_ranks(ok ? 0 : 1);
  long total = 0;
  for (long o : owned)
    total += o;
  if (rank == 0) {
    std::printf("grid %s, %d particles, interaction range %.6g m\n", grid_text(d->grid()).c_str(),
                pile.size(), d->range());
    for (int r = 0; r < size; ++r)
      std::printf("rank %d: owned %ld, ghosts %ld, neighbours %ld\n", r, owned[r], ghosts[r],
                  neighbors[r]);
    if (total != pile.size())
      std::printf("owned %ld particles in all, not %d\n", total, pile.size());
    std::printf("%s\n", failed == 0 && total == pile.size() ? "ok" : "FAILED");
  }
  return failed == 0 && total == pile.size() ? 0 : 1;
}
