// The ghost-exchange plan in one process (parallel/ghost_plan.hpp), on every Kokkos backend: a
// pile split into 2, 4 and 8 sub-domains; each rank's plan against brute force over all ranks
// and over all pairs of the neighbour list, and the packed rows unpacked into the receivers'
// ghost rows.
#include "backends.hpp"
#include "parallel/ghost_plan.hpp"
#include "pile.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace {

using namespace rolldem::parallel;
using rolldem::test::make_pile;
using rolldem::test::Pile;

template <class Exec>
class GhostPlanTest : public ::testing::Test {};
TYPED_TEST_SUITE(GhostPlanTest, rolldem::test::Backends, BackendNames);

Decomposition decompose(const Pile& p, int ranks, std::optional<Int3> grid = {}) {
  DecompositionRequest r;
  r.lo = p.lo;
  r.hi = p.hi;
  r.ranks = ranks;
  r.grid = grid;
  r.range = p.range();
  r.gravity = {0, 0, -9.81};
  return Decomposition::make(r);
}

// One rank's particles in one process: the global ids it owns (ascending) and their positions
// as a device View.
template <class Exec>
struct Rank {
  std::vector<int> ids;
  Kokkos::View<double* [3], typename Exec::memory_space> x;
  GhostPlan<typename Kokkos::View<double* [3], typename Exec::memory_space>::device_type> plan;
  std::map<int, std::vector<int>> sent; // neighbour rank -> global ids sent, in send order
};

template <class Exec>
std::vector<Rank<Exec>> split(const Pile& p, const Decomposition& d) {
  std::vector<Rank<Exec>> ranks(d.ranks());
  for (int i = 0; i < p.size(); ++i)
    ranks[d.owner(p.x[i])].ids.push_back(i);
  for (int r = 0; r < d.ranks(); ++r) {
    Rank<Exec>& rk = ranks[r];
    rk.x = decltype(rk.x)("x", rk.ids.size());
    auto h = Kokkos::create_mirror_view(rk.x);
    for (std::size_t m = 0; m < rk.ids.size(); ++m)
      for (int a = 0; a < 3; ++a)
        h(m, a) = p.x[rk.ids[m]][a];
    Kokkos::deep_copy(rk.x, h);
    rk.plan = make_ghost_plan(d, r, rk.x, static_cast<int>(rk.ids.size()), Exec());
    const auto index = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rk.plan.index);
    for (std::size_t k = 0; k < rk.plan.neighbors.size(); ++k) {
      std::vector<int>& s = rk.sent[rk.plan.neighbors[k]];
      for (int m = rk.plan.offset[k]; m < rk.plan.offset[k + 1]; ++m)
        s.push_back(rk.ids.at(index(m)));
    }
  }
  return ranks;
}

// Every rank's ghosts are exactly the particles of the other ranks within range of its
// sub-domain (brute force over every rank, adjacent or not), sent in the sender's row order;
// every pair of the neighbour list with two owners has each particle a ghost of the other's.
template <class Exec>
void check_plans(const Pile& p, const Decomposition& d, int* total_ghosts = nullptr) {
  const auto ranks = split<Exec>(p, d);
  const double range2 = p.range() * p.range();
  std::vector<std::set<int>> ghosts(d.ranks());
  int total = 0;
  for (int b = 0; b < d.ranks(); ++b) {
    const SubDomain box = d.bounds(b);
    for (int a = 0; a < d.ranks(); ++a) {
      if (a == b)
        continue;
      std::vector<int> expect; // a's particles within range of b, in a's (ascending) order
      for (int i : ranks[a].ids)
        if (box.distance2(p.x[i]) < range2)
          expect.push_back(i);
      const auto it = ranks[a].sent.find(b);
      const std::vector<int> got = it == ranks[a].sent.end() ? std::vector<int>{} : it->second;
      EXPECT_EQ(got, expect) << "rank " << a << " -> rank " << b;
      if (it == ranks[a].sent.end()) {
        EXPECT_TRUE(expect.empty()) << "rank " << b << " needs ghosts of non-adjacent rank " << a;
      }
      ghosts[b].insert(got.begin(), got.end());
      total += static_cast<int>(got.size());
    }
  }
  long pairs = 0, split_pairs = 0;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += (p.x[i][a] - p.x[j][a]) * (p.x[i][a] - p.x[j][a]);
      const double cut = p.radius[i] + p.radius[j] + p.skin;
      if (d2 >= cut * cut)
        continue;
      ++pairs;
      const int oi = d.owner(p.x[i]), oj = d.owner(p.x[j]);
      if (oi == oj)
        continue;
      ++split_pairs;
      EXPECT_TRUE(ghosts[oi].count(j)) << "pair " << i << "-" << j;
      EXPECT_TRUE(ghosts[oj].count(i)) << "pair " << i << "-" << j;
    }
  EXPECT_GT(pairs, p.size()); // a pile: several neighbours per particle
  if (d.ranks() > 1) {
    EXPECT_GT(split_pairs, 0);
  }
  if (total_ghosts)
    *total_ghosts = total;
}

TYPED_TEST(GhostPlanTest, TwoRanksSendExactlyWhatTheOtherNeeds) {
  const Pile p = make_pile(24, 12, 8);
  const Decomposition d = decompose(p, 2);
  EXPECT_EQ(d.grid(), (Int3{2, 1, 1}));
  int ghosts = 0;
  check_plans<TypeParam>(p, d, &ghosts);
  EXPECT_GT(ghosts, 0);
  EXPECT_LT(ghosts, p.size() / 2); // a layer, not the pile
}

TYPED_TEST(GhostPlanTest, FourRanksIncludeTheDiagonalNeighbor) {
  const Pile p = make_pile(16, 16, 6);
  const Decomposition d = decompose(p, 4);
  EXPECT_EQ(d.grid(), (Int3{2, 2, 1}));
  check_plans<TypeParam>(p, d);
  // The corner column near the centre line goes to the diagonal rank as well.
  const auto ranks = split<TypeParam>(p, d);
  EXPECT_FALSE(ranks[0].sent.at(3).empty());
}

TYPED_TEST(GhostPlanTest, EightRanksAndThinSubDomains) {
  // 2 x 2 x 2 (z cut too) and a grid whose sub-domains are only a little wider than the range.
  const Pile p = make_pile(12, 12, 12);
  check_plans<TypeParam>(p, decompose(p, 8, Int3{2, 2, 2}));
  const int fit = static_cast<int>((p.hi[0] - p.lo[0]) / p.range());
  ASSERT_GE(fit, 3);
  check_plans<TypeParam>(p, decompose(p, fit, Int3{fit, 1, 1}));
}

TYPED_TEST(GhostPlanTest, OneRankSendsNothing) {
  const Pile p = make_pile(6, 6, 6);
  const Decomposition d = decompose(p, 1);
  const auto ranks = split<TypeParam>(p, d);
  EXPECT_TRUE(ranks[0].plan.neighbors.empty());
  EXPECT_EQ(ranks[0].plan.total(), 0);
}

TYPED_TEST(GhostPlanTest, PackedRowsArriveInTheGhostRows) {
  using Exec = TypeParam;
  using Mem = typename Exec::memory_space;
  const Pile p = make_pile(16, 16, 6);
  const Decomposition d = decompose(p, 4);
  const auto ranks = split<Exec>(p, d);
  constexpr int kWidth = 18; // the used columns of a pair-state row (kernels/pair_state.hpp)
  auto value = [](int id, int c) { return id * 100.0 + c + 0.25; };
  // Each rank's rows: its own particles, then the ghosts, neighbour after neighbour (ascending),
  // each neighbour's rows in its send order.
  for (int b = 0; b < d.ranks(); ++b) {
    std::vector<int> ghost_ids;
    int n_ghosts = 0;
    for (int a : d.neighbors(b))
      n_ghosts += static_cast<int>(ranks[a].sent.count(b) ? ranks[a].sent.at(b).size() : 0);
    const int n_own = static_cast<int>(ranks[b].ids.size());
    Kokkos::View<double* [24], Kokkos::LayoutRight, Mem> rows_b("rows_b", n_own + n_ghosts);
    int first = n_own;
    for (int a : d.neighbors(b)) {
      const auto& ra = ranks[a];
      const auto k = static_cast<std::size_t>(
          std::find(ra.plan.neighbors.begin(), ra.plan.neighbors.end(), b) -
          ra.plan.neighbors.begin());
      ASSERT_LT(k, ra.plan.neighbors.size());
      Kokkos::View<double* [24], Kokkos::LayoutRight, Mem> rows_a("rows_a", ra.ids.size());
      auto h = Kokkos::create_mirror_view(rows_a);
      for (std::size_t m = 0; m < ra.ids.size(); ++m)
        for (int c = 0; c < 24; ++c)
          h(m, c) = c < kWidth ? value(ra.ids[m], c) : -1.0;
      Kokkos::deep_copy(rows_a, h);
      Kokkos::View<double**, Kokkos::LayoutRight, Mem> buffer("buffer", ra.plan.count(k), kWidth);
      pack_rows(rows_a, ra.plan.rows_for(k), buffer, 0, Exec());
      unpack_rows(buffer, rows_b, first, 0, Exec());
      first += ra.plan.count(k);
      const auto& s = ra.sent.at(b);
      ghost_ids.insert(ghost_ids.end(), s.begin(), s.end());
    }
    Exec().fence();
    ASSERT_EQ(first, n_own + n_ghosts);
    const auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows_b);
    for (int g = 0; g < n_ghosts; ++g)
      for (int c = 0; c < 24; ++c)
        ASSERT_EQ(hb(n_own + g, c), c < kWidth ? value(ghost_ids[g], c) : 0.0)
            << "rank " << b << " ghost " << g << " column " << c;
    for (int m = 0; m < n_own; ++m) // own rows untouched
      ASSERT_EQ(hb(m, 0), 0.0);
  }
}

TYPED_TEST(GhostPlanTest, PackAColumnRange) {
  using Exec = TypeParam;
  using Mem = typename Exec::memory_space;
  Kokkos::View<double* [6], Kokkos::LayoutRight, Mem> rows("rows", 5);
  auto h = Kokkos::create_mirror_view(rows);
  for (int i = 0; i < 5; ++i)
    for (int c = 0; c < 6; ++c)
      h(i, c) = 10 * i + c;
  Kokkos::deep_copy(rows, h);
  Kokkos::View<int*, Mem> index("index", 2);
  auto hi = Kokkos::create_mirror_view(index);
  hi(0) = 4;
  hi(1) = 1;
  Kokkos::deep_copy(index, hi);
  Kokkos::View<double**, Kokkos::LayoutRight, Mem> buffer("buffer", 2, 3);
  pack_rows(rows, index, buffer, 2, Exec()); // columns 2, 3, 4
  const auto hb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), buffer);
  EXPECT_EQ(hb(0, 0), 42);
  EXPECT_EQ(hb(0, 2), 44);
  EXPECT_EQ(hb(1, 1), 13);
  Kokkos::View<double* [6], Kokkos::LayoutRight, Mem> dst("dst", 4);
  unpack_rows(buffer, dst, 2, 3, Exec()); // rows 2, 3, columns 3, 4, 5
  const auto hd = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dst);
  EXPECT_EQ(hd(2, 3), 42);
  EXPECT_EQ(hd(3, 5), 14);
  EXPECT_EQ(hd(2, 2), 0);
  EXPECT_EQ(hd(1, 3), 0);
}

} // namespace
