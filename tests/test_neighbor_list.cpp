// Verlet list (kernels/neighbor_list.hpp) and cell binning (kernels/cell_list.hpp) on every
// backend, against an O(N^2) brute force on a random polydisperse cloud with a dense cluster.
// Everything here is combinatorial: the expected results are exact (the brute force evaluates
// the same cut-off expression in the same order, so even borderline pairs must agree).
#include "backends.hpp"
#include "kernels/cell_list.hpp"
#include "kernels/neighbor_list.hpp"
#include "kernels/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

namespace {

using namespace rolldem;

constexpr double kRMin = 0.75e-3, kRMax = 1.25e-3;
constexpr double kSkin = 0.25 * kRMin; // the Simulation default: skin_fraction 0.25 of r_min

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
  int n() const { return static_cast<int>(r.size()); }
};

// n_free spheres uniform in a 30 mm box plus n_cluster in a 3 mm cube (overlaps allowed: the
// list is geometric), radii uniform in [0.75, 1.25] mm.
Cloud make_cloud(int n_free, int n_cluster, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> box(0, 30e-3), cl(10e-3, 13e-3), rad(kRMin, kRMax);
  Cloud c;
  for (int i = 0; i < n_free + n_cluster; ++i) {
    // interleave the cluster members with the rest so they are not contiguous in index
    const bool in_cluster = i % 10 == 3 && n_cluster > 0 && (i / 10) < n_cluster;
    if (in_cluster)
      c.x.push_back({cl(rng), cl(rng), cl(rng)});
    else
      c.x.push_back({box(rng), box(rng), box(rng)});
    c.r.push_back(rad(rng));
  }
  return c;
}

template <class Space>
struct DeviceCloud {
  using Dev = Kokkos::Device<Space, typename Space::memory_space>;
  Kokkos::View<real* [3], Dev> x;
  Kokkos::View<real*, Dev> r;
  explicit DeviceCloud(const Cloud& c) : x("x", c.n()), r("r", c.n()) { upload(c); }
  void upload(const Cloud& c) {
    auto xh = Kokkos::create_mirror_view(x);
    auto rh = Kokkos::create_mirror_view(r);
    for (int i = 0; i < c.n(); ++i) {
      xh(i, 0) = c.x[i].x;
      xh(i, 1) = c.x[i].y;
      xh(i, 2) = c.x[i].z;
      rh(i) = c.r[i];
    }
    Kokkos::deep_copy(x, xh);
    Kokkos::deep_copy(r, rh);
  }
};

// Pairs with |x_i - x_j| < r_i + r_j + skin, same expression as the kernel, each pair once in
// the row of its lower index, rows ascending.
std::vector<std::vector<int>> brute_force(const Cloud& c, double skin) {
  std::vector<std::vector<int>> rows(c.n());
  for (int i = 0; i < c.n(); ++i) {
    const double xi = c.x[i].x, yi = c.x[i].y, zi = c.x[i].z, ri = c.r[i];
    for (int j = i + 1; j < c.n(); ++j) {
      const double ex = c.x[j].x - xi, ey = c.x[j].y - yi, ez = c.x[j].z - zi;
      const double cut = ri + c.r[j] + skin;
      if (ex * ex + ey * ey + ez * ez < cut * cut)
        rows[i].push_back(j);
    }
  }
  return rows;
}

template <class Space>
std::vector<std::vector<int>> rows_of(const NeighborList<Space>& nl, int n) {
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.neighbors);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
  std::vector<std::vector<int>> rows(n);
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n) {
      EXPECT_EQ(off(i + 1), off(i) + cnt(i)) << "rows are packed without gaps";
    }
    for (int k = 0; k < cnt(i); ++k)
      rows[i].push_back(nb(off(i) + k));
  }
  return rows;
}

double max_radius(const Cloud& c) {
  return *std::max_element(c.r.begin(), c.r.end());
}

// Exact, representable tag of the pair (i, j) and component d.
double tag(int i, int j, int d) {
  return 1e4 * i + j + 0.125 * (d + 1);
}

template <class T>
class NeighborListTest : public ::testing::Test {};
TYPED_TEST_SUITE(NeighborListTest, rolldem::test::Backends, BackendNames);

} // namespace

TYPED_TEST(NeighborListTest, MatchesBruteForceOnAClusteredPolydisperseCloud) {
  const Cloud c = make_cloud(2700, 300, 1);
  DeviceCloud<TypeParam> d(c);
  NeighborList<TypeParam> nl;
  nl.skin = kSkin;
  nl.build(d.x, d.r, c.n(), max_radius(c));
  const auto expect = brute_force(c, kSkin);
  const auto rows = rows_of(nl, c.n());
  size_t longest = 0, pairs = 0;
  for (int i = 0; i < c.n(); ++i) {
    ASSERT_EQ(rows[i], expect[i]) << "row " << i; // same set and ascending order
    for (size_t k = 1; k < rows[i].size(); ++k)
      ASSERT_LT(rows[i][k - 1], rows[i][k]);
    longest = std::max(longest, rows[i].size());
    pairs += rows[i].size();
  }
  EXPECT_GE(nl.capacity, static_cast<int>(pairs));
  EXPECT_EQ(nl.pairs, static_cast<int>(pairs));
  EXPECT_GT(longest, 50u) << "the cluster must make rows of very different lengths";
  EXPECT_GT(pairs, 10000u);
  EXPECT_EQ(nl.builds, 1);

  // The contact index (kernels/contact_index.hpp): every slot's owner is its row, and the
  // column of j lists exactly the slots whose neighbour is j, ascending (the fixed order of the
  // reaction sums, whatever order the parallel fill wrote them in).
  auto own = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.owner);
  auto coff = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.col_offset);
  auto cs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.col_slot);
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
  std::vector<std::vector<int>> column(c.n());
  for (int i = 0; i < c.n(); ++i)
    for (size_t m = 0; m < rows[i].size(); ++m) {
      ASSERT_EQ(own(off(i) + m), i);
      column[rows[i][m]].push_back(off(i) + static_cast<int>(m)); // ascending slots
    }
  ASSERT_EQ(coff(0), 0);
  for (int j = 0; j < c.n(); ++j) {
    ASSERT_EQ(coff(j + 1) - coff(j), static_cast<int>(column[j].size())) << "column " << j;
    for (size_t m = 0; m < column[j].size(); ++m)
      ASSERT_EQ(cs(coff(j) + m), column[j][m]) << "column " << j;
  }
}

TYPED_TEST(NeighborListTest, StrayParticleAndTinyCounts) {
  // A particle 1 m away makes the grid cap at ~4 cells per particle kick in (cells grow);
  // the list must stay exact.
  Cloud c = make_cloud(400, 0, 2);
  c.x.push_back({1.0, -0.5, 0.7});
  c.r.push_back(1e-3);
  {
    DeviceCloud<TypeParam> d(c);
    NeighborList<TypeParam> nl;
    nl.skin = kSkin;
    nl.build(d.x, d.r, c.n(), max_radius(c));
    EXPECT_EQ(rows_of(nl, c.n()), brute_force(c, kSkin));
  }
  // One particle, and two touching ones.
  for (int n : {1, 2}) {
    Cloud s;
    s.x = {{0, 0, 0}, {1.9e-3, 0, 0}};
    s.r = {1e-3, 1e-3};
    s.x.resize(n);
    s.r.resize(n);
    DeviceCloud<TypeParam> d(s);
    NeighborList<TypeParam> nl;
    nl.skin = kSkin;
    nl.build(d.x, d.r, n, 1e-3);
    EXPECT_EQ(rows_of(nl, n), brute_force(s, kSkin)) << n;
  }
}

TYPED_TEST(NeighborListTest, SkinCriterionForRebuilds) {
  const Cloud c = make_cloud(1500, 150, 3);
  DeviceCloud<TypeParam> d(c);
  NeighborList<TypeParam> nl;
  nl.skin = kSkin;
  EXPECT_TRUE(nl.needs_rebuild(d.x, c.n())); // never built
  nl.build(d.x, d.r, c.n(), max_radius(c));
  const auto rows = rows_of(nl, c.n());
  EXPECT_FALSE(nl.needs_rebuild(d.x, c.n()));

  // Every particle moves by 0.49 skin in a random direction: no rebuild needed, and indeed
  // every pair now in contact (|x_i - x_j| < r_i + r_j) is in the old list.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0, 1);
  Cloud moved = c;
  for (auto& x : moved.x) {
    Vec3 dir{g(rng), g(rng), g(rng)};
    x += (0.49 * kSkin / norm(dir)) * dir;
  }
  d.upload(moved);
  EXPECT_FALSE(nl.needs_rebuild(d.x, c.n()));
  const auto contacts = brute_force(moved, 0.0);
  int n_contacts = 0;
  for (int i = 0; i < c.n(); ++i)
    for (int j : contacts[i]) {
      ++n_contacts;
      ASSERT_TRUE(std::binary_search(rows[i].begin(), rows[i].end(), j)) << i << " " << j;
    }
  EXPECT_GT(n_contacts, 100);

  // One particle moves 0.51 skin away from where it was at the build: rebuild.
  Cloud one = c;
  one.x[777] += Vec3{0, -0.51 * kSkin, 0};
  d.upload(one);
  EXPECT_TRUE(nl.needs_rebuild(d.x, c.n()));
  // A different particle count always needs a rebuild.
  Kokkos::View<real* [3], typename DeviceCloud<TypeParam>::Dev> fewer("fewer", c.n() - 1);
  EXPECT_TRUE(nl.needs_rebuild(fewer, c.n() - 1));
}

TYPED_TEST(NeighborListTest, HistoryFollowsThePairToItsNewSlot) {
  Cloud c = make_cloud(2000, 0, 5);
  DeviceCloud<TypeParam> d(c);
  NeighborList<TypeParam> nl;
  nl.skin = kSkin;
  nl.rolling_history = true; // the EPSD spring is carried along with the shear
  nl.build(d.x, d.r, c.n(), max_radius(c));
  const int cap0 = nl.capacity;

  auto put_tags = [&](const std::vector<std::vector<int>>& rows) {
    auto sh = Kokkos::create_mirror_view(nl.cur.shear);
    auto sp = Kokkos::create_mirror_view(nl.cur.spring);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
    Kokkos::deep_copy(sh, 0.0);
    Kokkos::deep_copy(sp, 0.0);
    for (int i = 0; i < c.n(); ++i)
      for (size_t k = 0; k < rows[i].size(); ++k)
        if ((i + rows[i][k]) % 3 != 0) // some pairs carry no history: they must stay zero
          for (int dd = 0; dd < 3; ++dd) {
            sh(off(i) + k, dd) = tag(i, rows[i][k], dd);
            sp(off(i) + k, dd) = -tag(i, rows[i][k], dd);
          }
    Kokkos::deep_copy(nl.cur.shear, sh);
    Kokkos::deep_copy(nl.cur.spring, sp);
  };
  auto check = [&](const std::vector<std::vector<int>>& before,
                   const std::vector<std::vector<int>>& after, int& kept, int& fresh) {
    auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
    auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
    kept = fresh = 0;
    for (int i = 0; i < c.n(); ++i)
      for (size_t k = 0; k < after[i].size(); ++k) {
        const int j = after[i][k];
        const bool was = std::binary_search(before[i].begin(), before[i].end(), j);
        const bool tagged = was && (i + j) % 3 != 0;
        (was ? kept : fresh)++;
        for (int dd = 0; dd < 3; ++dd) {
          ASSERT_EQ(sh(off(i) + k, dd), tagged ? tag(i, j, dd) : 0.0) << i << " " << j;
          ASSERT_EQ(sp(off(i) + k, dd), tagged ? -tag(i, j, dd) : 0.0) << i << " " << j;
        }
      }
  };

  // 1) Small random moves (<= 0.45 skin): pairs near the cut-off enter and leave.
  auto rows0 = rows_of(nl, c.n());
  put_tags(rows0);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& x : c.x) {
    Vec3 dv{u(rng), u(rng), u(rng)};
    x += (0.45 * kSkin * u(rng) / norm(dv)) * dv;
  }
  d.upload(c);
  nl.build(d.x, d.r, c.n(), max_radius(c));
  auto rows1 = rows_of(nl, c.n());
  ASSERT_EQ(rows1, brute_force(c, kSkin));
  int kept = 0, fresh = 0, dropped = 0;
  check(rows0, rows1, kept, fresh);
  for (int i = 0; i < c.n(); ++i)
    for (int j : rows0[i])
      dropped += !std::binary_search(rows1[i].begin(), rows1[i].end(), j);
  printf("[ measured ] rebuild 1: %d pairs kept their history, %d new, %d dropped\n", kept, fresh,
         dropped);
  EXPECT_GT(kept, 1000);
  EXPECT_GT(fresh, 20);
  EXPECT_GT(dropped, 20);

  // 2) Contract the whole cloud towards its centre by 40 %: rows grow beyond the capacity,
  // so the new buffers are wider than the old ones; history still follows each pair.
  put_tags(rows1);
  for (auto& x : c.x)
    x = Vec3{15e-3, 15e-3, 15e-3} + 0.6 * (x - Vec3{15e-3, 15e-3, 15e-3});
  d.upload(c);
  nl.build(d.x, d.r, c.n(), max_radius(c));
  auto rows2 = rows_of(nl, c.n());
  ASSERT_EQ(rows2, brute_force(c, kSkin));
  EXPECT_GT(nl.capacity, cap0) << "the contraction must exercise capacity growth";
  check(rows1, rows2, kept, fresh);
  EXPECT_GT(kept, 100);
  EXPECT_GT(fresh, 1000);

  // 3) The particles are renumbered (as a spatial sort does): pair (a, b) was (p a, p b), in the
  // row of the smaller old index; seen from the other body its history changes sign.
  put_tags(rows2);
  std::vector<int> perm(c.n());
  for (int i = 0; i < c.n(); ++i)
    perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  Cloud cp = c;
  for (int a = 0; a < c.n(); ++a)
    cp.x[a] = c.x[perm[a]], cp.r[a] = c.r[perm[a]];
  Kokkos::View<int*, typename DeviceCloud<TypeParam>::Dev> pv("perm", c.n());
  auto pvh = Kokkos::create_mirror_view(pv);
  for (int a = 0; a < c.n(); ++a)
    pvh(a) = perm[a];
  Kokkos::deep_copy(pv, pvh);
  d.upload(cp);
  nl.set_permutation(pv);
  nl.build(d.x, d.r, c.n(), max_radius(cp));
  {
    const auto rows3 = rows_of(nl, c.n());
    ASSERT_EQ(rows3, brute_force(cp, kSkin));
    auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
    auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.offset);
    int flipped = 0, carried = 0;
    for (int a = 0; a < c.n(); ++a)
      for (size_t k = 0; k < rows3[a].size(); ++k) {
        const int oa = perm[a], ob = perm[rows3[a][k]];
        const int owner = std::min(oa, ob), other = std::max(oa, ob);
        const bool tagged = (owner + other) % 3 != 0; // every pair was in rows2 (same geometry)
        const double sign = oa < ob ? 1 : -1;
        carried += tagged;
        flipped += tagged && sign < 0;
        for (int dd = 0; dd < 3; ++dd) {
          ASSERT_EQ(sh(off(a) + k, dd), tagged ? sign * tag(owner, other, dd) : 0.0) << a;
          ASSERT_EQ(sp(off(a) + k, dd), tagged ? -sign * tag(owner, other, dd) : 0.0) << a;
        }
      }
    EXPECT_GT(carried, 1000);
    EXPECT_GT(flipped, 300); // a random renumbering flips about half the pairs
  }
  c = cp;

  // 4) invalidate(): the next build forgets all history.
  put_tags(rows2);
  nl.invalidate();
  nl.build(d.x, d.r, c.n(), max_radius(c));
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.shear);
  auto sp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.spring);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.cur.count);
  ASSERT_EQ(cnt.extent(0), static_cast<size_t>(c.n()));
  for (int k = 0; k < nl.pairs; ++k)
    for (int dd = 0; dd < 3; ++dd) {
      ASSERT_EQ(sh(k, dd), 0.0);
      ASSERT_EQ(sp(k, dd), 0.0);
    }
}

TYPED_TEST(NeighborListTest, CellListBinsEveryParticleOnceInItsCell) {
  const Cloud c = make_cloud(2700, 300, 8);
  DeviceCloud<TypeParam> d(c);
  CellList<TypeParam> cells;
  const double min_size = 2 * kRMax + kSkin;
  for (int n : {c.n(), 1234}) { // the second build reuses (larger) allocations
    cells.build(d.x, n, min_size);
    const auto g = cells.grid;
    const int nc = cells.n_cells();
    const double size = 1 / g.inv_size[0];
    EXPECT_EQ(g.inv_size[1], g.inv_size[0]); // cubic cells without periodic axes
    EXPECT_EQ(g.inv_size[2], g.inv_size[0]);
    EXPECT_GE(size, min_size * (1 - 1e-15));
    EXPECT_LE(nc, 4.0 * n + 64);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cells.cell_offset);
    auto parts = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cells.particles);
    auto cof = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cells.cell_of);
    ASSERT_EQ(off(0), 0);
    ASSERT_EQ(off(nc), n);
    std::vector<int> seen(n, 0);
    for (int cell = 0; cell < nc; ++cell) {
      ASSERT_LE(off(cell), off(cell + 1));
      const int cx = cell % g.dims[0], cy = (cell / g.dims[0]) % g.dims[1],
                cz = cell / (g.dims[0] * g.dims[1]);
      for (int k = off(cell); k < off(cell + 1); ++k) {
        const int p = parts(k);
        ASSERT_GE(p, 0);
        ASSERT_LT(p, n);
        ++seen[p];
        ASSERT_EQ(cof(p), cell);
        const Vec3 x = c.x[p];
        ASSERT_EQ(cell, g.index(g.coord(x.x, 0), g.coord(x.y, 1), g.coord(x.z, 2)));
        // The cell's box holds the position (to rounding of lo + c * size).
        const double xs[3] = {x.x, x.y, x.z};
        const int cc[3] = {cx, cy, cz};
        for (int dd = 0; dd < 3; ++dd) {
          ASSERT_GE(xs[dd], g.lo[dd] + cc[dd] * size - 1e-12 * size) << p;
          ASSERT_LE(xs[dd], g.lo[dd] + (cc[dd] + 1) * size + 1e-12 * size) << p;
        }
      }
    }
    for (int p = 0; p < n; ++p)
      ASSERT_EQ(seen[p], 1) << "particle " << p;
  }
}

// The blocked force launch's deferred list (ContactIndex::build_deferred): for any number of
// stripes, exactly the particles whose column holds a slot of a row before their own stripe,
// ascending (a missing one would keep a stale force, a duplicate be summed twice).
TYPED_TEST(NeighborListTest, DeferredListHoldsExactlyTheParticlesReachedFromAnEarlierStripe) {
  const Cloud c = make_cloud(2700, 300, 3);
  DeviceCloud<TypeParam> d(c);
  NeighborList<TypeParam> nl;
  nl.skin = kSkin;
  nl.build(d.x, d.r, c.n(), max_radius(c));
  const int n = c.n();
  const auto rows = rows_of(nl, n);
  std::vector<int> first(n); // the lowest row holding i, or i
  for (int i = 0; i < n; ++i)
    first[i] = i;
  for (int i = n - 1; i >= 0; --i)
    for (int j : rows[i])
      first[j] = std::min(first[j], i);
  using Index = ContactIndex<TypeParam>;
  for (int s : {2, 3, 7, 64}) {
    nl.index.build_deferred(n, s, TypeParam());
    std::vector<int> expect;
    for (int i = 0; i < n; ++i) {
      int t = 0; // the stripe holding i, by search
      while (Index::stripe_begin(n, s, t + 1) <= i)
        ++t;
      ASSERT_LT(t, s);
      ASSERT_EQ(Index::stripe_of(n, s, i), t);
      if (first[i] < Index::stripe_begin(n, s, t))
        expect.push_back(i);
    }
    auto list = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), nl.index.deferred);
    std::vector<int> got(list.data(), list.data() + nl.index.n_deferred);
    EXPECT_EQ(nl.index.stripes, s);
    EXPECT_EQ(got, expect) << "stripes " << s;
    EXPECT_GT(expect.size(), 0u) << "stripes " << s << ": the cloud must have some";
  }
  nl.index.build_deferred(n, 1, TypeParam());
  EXPECT_EQ(nl.index.n_deferred, 0);
}

// The spatial sort made in the execution space (what device backends use, kernels/spatial_sort.hpp)
// is the host's order, permutation for permutation: on the clustered cloud, on a slab-shaped one
// (another longest axis), on a cloud with a stray particle far away and with non-finite
// coordinates (the watchdog's business; the order must still be a permutation), and on 0 and 1
// particles. A test that the order does what it is for: consecutive indices end up close.
TYPED_TEST(NeighborListTest, DeviceSpatialOrderIsTheHostOrder) {
  const double cell = 2 * kRMax + kSkin;
  auto check = [&](const Cloud& c, const char* what) -> std::vector<int> {
    DeviceCloud<TypeParam> d(c);
    const auto host_x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), d.x);
    const std::vector<int> expect = spatial_order(host_x, c.n(), cell);
    const auto perm = spatial_order_in(d.x, c.n(), cell, TypeParam());
    const auto got_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), perm);
    const std::vector<int> got(got_h.data(), got_h.data() + c.n());
    EXPECT_EQ(got, expect) << what;
    std::vector<int> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < c.n(); ++i)
      if (sorted[i] != i) {
        ADD_FAILURE() << what << ": not a permutation";
        break;
      }
    return got;
  };
  const Cloud cloud = make_cloud(3000, 300, 7);
  const std::vector<int> order = check(cloud, "clustered cloud");
  // Locality: after the sort, consecutive particles are far closer on average than before.
  double before = 0, after = 0;
  for (int k = 1; k < cloud.n(); ++k) {
    auto dist = [&](int i, int j) {
      const Vec3 e = cloud.x[i] - cloud.x[j];
      return std::sqrt(dot(e, e));
    };
    before += dist(k - 1, k);
    after += dist(order[k - 1], order[k]);
  }
  EXPECT_LT(after, 0.25 * before);

  Cloud slab = make_cloud(2000, 0, 8);
  for (auto& p : slab.x)
    p = {p.x * 0.1, p.y * 0.2, p.z * 3}; // longest along z
  check(slab, "slab along z");
  Cloud stray = make_cloud(500, 0, 9);
  stray.x[17] = {1e3, -2e3, 5e2};
  check(stray, "a stray particle");
  Cloud broken = make_cloud(500, 0, 10);
  broken.x[3] = {std::nan(""), 0.01, 0.01};
  broken.x[40] = {0.01, std::numeric_limits<double>::infinity(), 0.01};
  check(broken, "non-finite coordinates");
  check(make_cloud(1, 0, 11), "one particle");
  check(Cloud{}, "no particle");
}
