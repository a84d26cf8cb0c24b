// Contact histories by partner global id (kernels/pair_histories.hpp), in one process, every
// backend, double and mixed precision: a pile's list with a distinct history in every slot; each
// particle's records seen from itself (the sign of every component where the particle is the
// slot's column, not its row); the particles shuffled (new local indices: many pairs change
// orientation) and some moved (pairs come and go); the records gathered, a list built afresh and
// the histories re-attached: every slot has its pair's history in its orientation, new pairs
// zero, and the same bits as the kernels' own transfer after a permutation.
#include "backends.hpp"
#include "kernels/pair_histories.hpp"
#include "pile.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

namespace {

using namespace rolldem;

template <class Exec>
class PairHistoriesTest : public ::testing::Test {};
TYPED_TEST_SUITE(PairHistoriesTest, rolldem::test::Backends, BackendNames);

// The history of pair (a, b), a < b global ids, component d, seen from a: distinct, not exact in
// float, and different for shear and spring.
double g(int a, int b, int d, bool spring) {
  return (a * 4096.0 + b) * 1e-3 + d * 0.1 + (spring ? 0.05 : 0.01);
}
template <class H>
H oriented(int from, int to, int d, bool spring) {
  return from < to ? static_cast<H>(g(from, to, d, spring))
                   : -static_cast<H>(g(to, from, d, spring));
}

template <class Exec, class P>
struct Setup {
  using Device = Kokkos::Device<Exec, typename Exec::memory_space>;
  Kokkos::View<typename P::state* [3], Device> x;
  Kokkos::View<typename P::state*, Device> radius;
  Kokkos::View<int*, Device> id;
  int n = 0;
};

template <class Exec, class P>
Setup<Exec, P> upload(const test::Pile& pile, const std::vector<int>& order,
                      const std::vector<int>& ids, const std::vector<std::array<double, 3>>& x) {
  Setup<Exec, P> s;
  s.n = static_cast<int>(order.size());
  s.x = decltype(s.x)("x", s.n);
  s.radius = decltype(s.radius)("r", s.n);
  s.id = decltype(s.id)("id", s.n);
  auto hx = Kokkos::create_mirror_view(s.x);
  auto hr = Kokkos::create_mirror_view(s.radius);
  auto hi = Kokkos::create_mirror_view(s.id);
  for (int m = 0; m < s.n; ++m) {
    const int i = order[m]; // particle i of the pile at row m
    for (int a = 0; a < 3; ++a)
      hx(m, a) = static_cast<typename P::state>(x[i][a]);
    hr(m) = static_cast<typename P::state>(pile.radius[i]);
    hi(m) = ids[i];
  }
  Kokkos::deep_copy(s.x, hx);
  Kokkos::deep_copy(s.radius, hr);
  Kokkos::deep_copy(s.id, hi);
  return s;
}

template <class Exec, class P>
void build(NeighborList<Exec, P>& list, const Setup<Exec, P>& s, const test::Pile& pile) {
  list.build(s.x, s.radius, s.n, pile.r_max, Exec());
}

// Every slot of `list` against the oriented history of its pair (or zero for pairs not in
// `had`); returns the slots checked.
template <class Exec, class P>
int check_slots(const NeighborList<Exec, P>& list, const Setup<Exec, P>& s,
                const std::set<std::pair<int, int>>& had) {
  using H = typename P::force;
  const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.offset);
  const auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.count);
  const auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.neighbors);
  const auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.shear);
  const auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.spring);
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.id);
  int slots = 0;
  for (int i = 0; i < s.n; ++i)
    for (int k = off(i); k < off(i) + cnt(i); ++k) {
      const int a = id(i), b = id(nb(k));
      const bool old = had.count({std::min(a, b), std::max(a, b)}) > 0;
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(sh(k, d), old ? oriented<H>(a, b, d, false) : H(0)) << a << "-" << b << " " << d;
        EXPECT_EQ(sp(k, d), old ? oriented<H>(a, b, d, true) : H(0)) << a << "-" << b << " " << d;
      }
      ++slots;
    }
  return slots;
}

template <class Exec, class P>
void run_case() {
  using H = typename P::force;
  using Device = Kokkos::Device<Exec, typename Exec::memory_space>;
  const test::Pile pile = test::make_pile(10, 10, 6);
  const int n = pile.size();
  std::mt19937_64 rng(27);
  // Global ids in a shuffled order, so the rows of the first list hold both orientations.
  std::vector<int> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto s0 = upload<Exec, P>(pile, order, ids, pile.x);

  NeighborList<Exec, P> list;
  list.skin = static_cast<real>(pile.skin);
  list.rolling_history = true;
  build(list, s0, pile);
  // A distinct history in every slot, seen from the slot's row.
  std::set<std::pair<int, int>> pairs;
  {
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.offset);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.count);
    auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.neighbors);
    auto sh = Kokkos::create_mirror_view(list.cur.shear);
    auto sp = Kokkos::create_mirror_view(list.cur.spring);
    for (int i = 0; i < n; ++i)
      for (int k = off(i); k < off(i) + cnt(i); ++k) {
        const int a = ids[i], b = ids[nb(k)];
        pairs.insert({std::min(a, b), std::max(a, b)});
        for (int d = 0; d < 3; ++d) {
          sh(k, d) = oriented<H>(a, b, d, false);
          sp(k, d) = oriented<H>(a, b, d, true);
        }
      }
    Kokkos::deep_copy(list.cur.shear, sh);
    Kokkos::deep_copy(list.cur.spring, sp);
  }
  ASSERT_GT(pairs.size(), static_cast<size_t>(n)); // about 1.7 pairs per particle

  // Each particle's records: every pair it is in, seen from itself, sorted by partner id.
  const auto rec = extract_histories(list, s0.id, n, Exec());
  ASSERT_EQ(rec.records(), static_cast<int>(2 * pairs.size()));
  {
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec.offset);
    auto partner = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec.partner);
    auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec.shear);
    auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rec.spring);
    for (int p = 0; p < n; ++p) {
      const int a = ids[p];
      for (int r = off(p); r < off(p + 1); ++r) {
        const int b = partner(r);
        if (r > off(p)) {
          ASSERT_LT(partner(r - 1), b);
        }
        ASSERT_TRUE(pairs.count({std::min(a, b), std::max(a, b)}));
        for (int d = 0; d < 3; ++d) {
          ASSERT_EQ(sh(r, d), oriented<H>(a, b, d, false)) << a << " sees " << b;
          ASSERT_EQ(sp(r, d), oriented<H>(a, b, d, true)) << a << " sees " << b;
        }
      }
    }
  }

  // New local indices (a shuffle) and some particles moved (pairs come and go).
  std::vector<int> perm(n); // perm[new row] = old row
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::array<double, 3>> moved = pile.x;
  for (int i = 0; i < n; i += 7)
    moved[i][0] += 0.6 * pile.r_max;
  const auto s1 = upload<Exec, P>(pile, perm, ids, moved);
  Kokkos::View<int*, Device> rows("perm", n);
  auto hrows = Kokkos::create_mirror_view(rows);
  for (int m = 0; m < n; ++m)
    hrows(m) = perm[m];
  Kokkos::deep_copy(rows, hrows);
  const auto rec1 = gather_histories(rec, rows, Exec());

  NeighborList<Exec, P> fresh;
  fresh.skin = list.skin;
  fresh.rolling_history = true;
  build(fresh, s1, pile); // a first build: zero histories
  attach_histories(fresh, s1.id, n, rec1, Exec());
  const int slots = check_slots(fresh, s1, pairs);
  EXPECT_GT(slots, n);

  // The kernels' own transfer after the same permutation gives the same bits.
  list.set_permutation(rows);
  build(list, s1, pile);
  ASSERT_EQ(list.pairs, fresh.pairs);
  const auto a_sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.shear);
  const auto b_sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh.cur.shear);
  const auto a_sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.cur.spring);
  const auto b_sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh.cur.spring);
  for (int k = 0; k < list.pairs; ++k)
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(a_sh(k, d), b_sh(k, d)) << "slot " << k;
      ASSERT_EQ(a_sp(k, d), b_sp(k, d)) << "slot " << k;
    }
  // Some pairs were new (zero) and some lost: the moves did change the list.
  std::set<std::pair<int, int>> now;
  {
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh.cur.offset);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh.cur.count);
    auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fresh.cur.neighbors);
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s1.id);
    for (int i = 0; i < n; ++i)
      for (int k = off(i); k < off(i) + cnt(i); ++k)
        now.insert({std::min(id(i), id(nb(k))), std::max(id(i), id(nb(k)))});
  }
  int added = 0, lost = 0;
  for (const auto& q : now)
    added += pairs.count(q) == 0;
  for (const auto& q : pairs)
    lost += now.count(q) == 0;
  EXPECT_GT(added, 0);
  EXPECT_GT(lost, 0);
}

TYPED_TEST(PairHistoriesTest, ReattachedByPartnerIdInTheNewOrientation) {
  run_case<TypeParam, DoublePrecision>();
  run_case<TypeParam, MixedPrecision>();
}

} // namespace
