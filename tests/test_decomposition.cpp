// The domain decomposition's geometry (parallel/decomposition.hpp), no MPI: the grid chosen for a
// box and a rank count, the checks that refuse a decomposition before any step, the sub-domain
// bounds, the owner of a point and the adjacent ranks; rebalancing's moved cut planes.
#include "parallel/decomposition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace {

using namespace rolldem::parallel;

const Vec3d kDown{0, 0, -9.81};
const Vec3d kNoGravity{0, 0, 0};

std::string error_of(const DecompositionRequest& r) {
  try {
    Decomposition::make(r);
  } catch (const DecompositionError& e) {
    return e.what();
  }
  return "";
}

TEST(ChooseGrid, APileUnderGravityIsCutInXAndYWithTheLeastSurface) {
  // A cube: 2 x 2 x 1 (cut area 2 L^2) beats 4 x 1 x 1 (3 L^2), and z stays whole.
  EXPECT_EQ(choose_grid({0.1, 0.1, 0.1}, 4, 0.01, kDown), (Int3{2, 2, 1}));
  // A long box: 4 x 1 x 1 (3 * 0.1 * 0.05) beats 2 x 2 x 1 (0.1 * 0.05 + 0.3 * 0.05).
  EXPECT_EQ(choose_grid({0.3, 0.1, 0.05}, 4, 0.01, kDown), (Int3{4, 1, 1}));
  EXPECT_EQ(choose_grid({0.1, 0.1, 0.1}, 1, 0.01, kDown), (Int3{1, 1, 1}));
  // A prime rank count along the longer horizontal edge.
  EXPECT_EQ(choose_grid({0.1, 0.2, 0.05}, 3, 0.01, kDown), (Int3{1, 3, 1}));
}

TEST(ChooseGrid, TheAxisOfGravityIsCutOnlyWhenNothingElseFits) {
  // A tall column: a z cut would be smaller (0.01 against 0.1 m^2) but loads the bottom rank.
  EXPECT_EQ(choose_grid({0.1, 0.1, 1.0}, 2, 0.01, kDown), (Int3{2, 1, 1}));
  // Without gravity the least surface wins.
  EXPECT_EQ(choose_grid({0.1, 0.1, 1.0}, 2, 0.01, kNoGravity), (Int3{1, 1, 2}));
  EXPECT_EQ(choose_grid({0.1, 0.1, 0.1}, 8, 0.01, kNoGravity), (Int3{2, 2, 2}));
  // A tie in cut area: x is cut first, then y.
  EXPECT_EQ(choose_grid({0.1, 0.1, 0.1}, 2, 0.01, kNoGravity), (Int3{2, 1, 1}));
  EXPECT_EQ(choose_grid({0.1, 0.1, 0.1}, 4, 0.01, kNoGravity), (Int3{2, 2, 1}));
  // Gravity along x: x is the axis left whole (y before z at a tie).
  EXPECT_EQ(choose_grid({1.0, 0.1, 0.1}, 2, 0.01, {-9.81, 0, 0}), (Int3{1, 2, 1}));
  EXPECT_EQ(choose_grid({1.0, 0.1, 0.1}, 4, 0.01, {-9.81, 0, 0}), (Int3{1, 2, 2}));
  // Too thin to cut across: x and y are 0.01 m, narrower than two ranges of 0.006 m.
  EXPECT_EQ(choose_grid({0.01, 0.01, 1.0}, 2, 0.006, kDown), (Int3{1, 1, 2}));
}

TEST(ChooseGrid, RefusesWhenNoGridFits) {
  try {
    choose_grid({0.02, 0.02, 0.02}, 8, 0.015, kDown);
    FAIL() << "8 sub-domains of a 0.02 m box at a range of 0.015 m";
  } catch (const DecompositionError& e) {
    EXPECT_NE(std::string(e.what()).find("no grid of 8 sub-domains"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 1 x 1 x 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(choose_grid({1, 1, 1}, 0, 0.01, kDown), DecompositionError);
}

TEST(Decomposition, RefusesAGridThatIsNotTheRankCount) {
  DecompositionRequest r;
  r.hi = {0.3, 0.3, 0.1};
  r.ranks = 4;
  r.range = 0.01;
  r.grid = Int3{3, 2, 1};
  r.grid_where = "pile.toml:7:13: parallel.ranks_grid";
  const std::string e = error_of(r);
  EXPECT_EQ(e.rfind("pile.toml:7:13: parallel.ranks_grid: 3 x 2 x 1 makes 6 sub-domains but the "
                    "run has 4 ranks",
                    0),
            0u)
      << e;
  r.grid = Int3{4, 1, 1};
  EXPECT_EQ(error_of(r), "");
  r.grid = Int3{4, 0, 1};
  EXPECT_NE(error_of(r).find("every entry must be >= 1"), std::string::npos);
  r.grid = Int3{-2, -2, 1};
  EXPECT_NE(error_of(r).find("every entry must be >= 1"), std::string::npos);
}

TEST(Decomposition, RefusesASubDomainThinnerThanTheInteractionRange) {
  DecompositionRequest r;
  r.lo = {0, 0, 0};
  r.hi = {0.1, 0.04, 0.1};
  r.ranks = 4;
  r.range = 0.0125; // 2 r_max + skin
  r.grid = Int3{1, 4, 1};
  const std::string e = error_of(r);
  EXPECT_NE(e.find("parallel.ranks_grid: sub-domains 0.01 m wide along y (0.04 m / 4) are "
                   "thinner than the interaction range 0.0125 m"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("at most 3 fit along y"), std::string::npos) << e;
  r.grid = Int3{1, 3, 1};
  r.ranks = 3;
  EXPECT_EQ(error_of(r), ""); // 0.01333 m >= 0.0125 m
  // Exactly the range is enough: no pair then reaches past the adjacent sub-domain.
  r.range = 0.04 / 3;
  EXPECT_EQ(error_of(r), "");
  r.range = std::nextafter(0.04 / 3, 1.0);
  EXPECT_NE(error_of(r), "");
  // An uncut axis may be thinner than the range.
  r.hi = {0.001, 0.04, 0.001};
  r.range = 0.0125;
  EXPECT_EQ(error_of(r), "");
}

TEST(Decomposition, RefusesABadBoxOrRange) {
  DecompositionRequest r;
  r.lo = {0, 0, 0};
  r.hi = {1, -1, 1};
  r.range = 0.1;
  EXPECT_NE(error_of(r).find("empty or not finite along y"), std::string::npos);
  r.hi = {1, 1, INFINITY};
  EXPECT_NE(error_of(r).find("along z"), std::string::npos);
  r.hi = {1, 1, 1};
  r.range = 0;
  EXPECT_NE(error_of(r).find("interaction range must be > 0"), std::string::npos);
}

Decomposition make(const Int3& grid, double range = 0.01) {
  DecompositionRequest r;
  r.lo = {0.0, 0.0, 0.2};
  r.hi = {0.3, 0.3, 0.5};
  r.ranks = grid[0] * grid[1] * grid[2];
  r.grid = grid;
  r.range = range;
  return Decomposition::make(r);
}

TEST(Decomposition, RanksAndCoordinatesAreOneToOne) {
  const Decomposition d = make({3, 2, 4});
  EXPECT_EQ(d.ranks(), 24);
  for (int r = 0; r < d.ranks(); ++r)
    EXPECT_EQ(d.rank_of(d.coords(r)), r);
  EXPECT_EQ(d.coords(1), (Int3{1, 0, 0})); // x fastest
  EXPECT_EQ(d.coords(3), (Int3{0, 1, 0}));
  EXPECT_EQ(d.coords(6), (Int3{0, 0, 1}));
  ASSERT_EQ(d.cuts(0).size(), 2u);
  EXPECT_DOUBLE_EQ(d.cuts(0)[0], 0.1);
  EXPECT_DOUBLE_EQ(d.cuts(0)[1], 0.2);
  EXPECT_TRUE(d.cuts(1).size() == 1u && d.cuts(2).size() == 3u);
}

TEST(Decomposition, EveryPointHasExactlyOneOwnerAndLiesInItsBounds) {
  const Decomposition d = make({3, 2, 4});
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> u(-0.5, 1.0); // inside and well outside the box
  std::vector<Vec3d> points;
  for (int k = 0; k < 20000; ++k)
    points.push_back({u(rng), u(rng), u(rng)});
  for (int a = 0; a < 3; ++a) // points exactly on every cut plane
    for (double c : d.cuts(a))
      for (int k = 0; k < 50; ++k) {
        Vec3d p{u(rng), u(rng), u(rng)};
        p[a] = c;
        points.push_back(p);
      }
  for (const Vec3d& p : points) {
    const int o = d.owner(p);
    ASSERT_GE(o, 0);
    ASSERT_LT(o, d.ranks());
    int holders = 0;
    for (int r = 0; r < d.ranks(); ++r) {
      const SubDomain b = d.bounds(r);
      bool in = true;
      for (int a = 0; a < 3; ++a)
        in &= p[a] >= b.lo[a] && p[a] < b.hi[a]; // half open: a cut belongs to the upper side
      holders += in;
      if (in) {
        ASSERT_EQ(r, o);
      }
    }
    ASSERT_EQ(holders, 1) << p[0] << " " << p[1] << " " << p[2];
    ASSERT_EQ(d.bounds(o).distance2(p), 0.0);
  }
  // A point on a cut plane belongs to the upper sub-domain.
  const double cut = d.cuts(0)[0];
  EXPECT_EQ(d.coords(d.owner({cut, 0.1, 0.3}))[0], 1);
  EXPECT_EQ(d.coords(d.owner({std::nextafter(cut, 0.0), 0.1, 0.3}))[0], 0);
}

TEST(Decomposition, OuterFacesAreOpen) {
  const Decomposition d = make({2, 1, 1});
  EXPECT_EQ(d.bounds(0).lo[0], -INFINITY);
  EXPECT_EQ(d.bounds(1).hi[0], INFINITY);
  EXPECT_DOUBLE_EQ(d.bounds(0).hi[0], 0.15);
  EXPECT_EQ(d.owner({-1e9, 0, 0}), 0);
  EXPECT_EQ(d.owner({1e9, 1e9, -1e9}), 1);
}

TEST(Decomposition, NeighborsAreTheAdjacentSubDomains) {
  const Decomposition d = make({3, 3, 3});
  EXPECT_EQ(d.neighbors(d.rank_of({1, 1, 1})).size(), 26u);
  EXPECT_EQ(d.neighbors(0).size(), 7u);
  EXPECT_EQ(d.neighbors(d.rank_of({1, 0, 0})).size(), 11u);
  for (int r = 0; r < d.ranks(); ++r) {
    const auto n = d.neighbors(r);
    EXPECT_TRUE(std::is_sorted(n.begin(), n.end()));
    for (int s : n) {
      const auto back = d.neighbors(s);
      EXPECT_TRUE(std::find(back.begin(), back.end(), r) != back.end()); // symmetric
      const Int3 a = d.coords(r), b = d.coords(s);
      for (int k = 0; k < 3; ++k)
        EXPECT_LE(std::abs(a[k] - b[k]), 1);
    }
  }
  EXPECT_TRUE(make({1, 1, 1}).neighbors(0).empty());
  EXPECT_EQ(make({2, 1, 1}).neighbors(0), std::vector<int>{1});
}

TEST(Decomposition, WithinTheRangeOfASubDomainIsInItOrANeighbor) {
  // Why the range check exists: with every sub-domain at least `range` wide, whatever lies
  // within the range of a sub-domain lies in it or in one of its neighbours, so ghosts come from
  // the adjacent ranks only. Sub-domains exactly 0.075 m wide along y and z.
  const Decomposition d = make({4, 4, 4}, 0.075);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.2, 0.6);
  for (int k = 0; k < 20000; ++k) {
    const Vec3d p{u(rng), u(rng), u(rng)};
    const int o = d.owner(p);
    for (int r = 0; r < d.ranks(); ++r) {
      if (r == o || d.bounds(r).distance2(p) >= d.range() * d.range())
        continue;
      const auto n = d.neighbors(r);
      ASSERT_TRUE(std::find(n.begin(), n.end(), o) != n.end()) << "rank " << r << ", owner " << o;
    }
  }
}

TEST(Decomposition, ChosenWhenTheGridIsAbsent) {
  DecompositionRequest r;
  r.lo = {0, 0, 0};
  r.hi = {0.1, 0.1, 0.06};
  r.ranks = 4;
  r.range = 0.01;
  r.gravity = kDown;
  const Decomposition d = Decomposition::make(r);
  EXPECT_EQ(d.grid(), (Int3{2, 2, 1}));
  EXPECT_EQ(grid_text(d.grid()), "2 x 2 x 1");
}

TEST(CutSurface, IsTheAreaOfTheCutPlanes) {
  EXPECT_DOUBLE_EQ(cut_surface({1, 1, 1}, {1, 2, 3}), 0);
  EXPECT_DOUBLE_EQ(cut_surface({2, 1, 1}, {1, 2, 3}), 6);
  EXPECT_DOUBLE_EQ(cut_surface({1, 3, 2}, {1, 2, 3}), 2 * 3 + 1 * 2);
  EXPECT_EQ(vertical_axis({0, 0, -9.81}), 2);
  EXPECT_EQ(vertical_axis({0, 0, 0}), -1);
  EXPECT_EQ(vertical_axis({1, -3, 2}), 1);
}

// A histogram of points along x over [lo, hi] (the other axes uncut).
AxisHistograms histogram_x(const std::vector<double>& xs, double lo, double hi, int bins = 512) {
  AxisHistograms h;
  h.lo = {lo, 0, 0};
  h.hi = {hi, 1, 1};
  h.bins[0].assign(bins, 0.0);
  for (double x : xs)
    h.bins[0][h.bin(0, x)] += 1;
  return h;
}

Decomposition four_slabs_in_x() {
  DecompositionRequest r;
  r.hi = {1, 1, 1};
  r.ranks = 4;
  r.grid = Int3{4, 1, 1};
  r.range = 0.05;
  return Decomposition::make(r);
}

// Particles all in the lower half: each cut moves toward its quantile, but no further than a
// range inside the slabs it divides now (so nobody jumps over a sub-domain), and repeated
// rebalances converge to the quantiles.
TEST(Rebalance, CutsMoveTowardTheQuantilesAtMostIntoTheAdjacentSlabs) {
  const Decomposition d = four_slabs_in_x();
  std::vector<double> xs;
  for (int k = 0; k < 100000; ++k)
    xs.push_back(0.5 * (k + 0.5) / 100000);
  const AxisHistograms h = histogram_x(xs, 0, 1);
  const Decomposition once = d.rebalanced(h);
  ASSERT_EQ(once.cuts(0).size(), 3u);
  EXPECT_NEAR(once.cuts(0)[0], 0.125, 1e-3);        // its quantile: within reach
  EXPECT_NEAR(once.cuts(0)[1], 0.25 + 0.05, 1e-12); // wants 0.25: a range above cut 0's old place
  EXPECT_NEAR(once.cuts(0)[2], 0.5 + 0.05, 1e-12);  // wants 0.375: a range above cut 1's
  EXPECT_EQ(once.grid(), d.grid());
  EXPECT_TRUE(once.cuts(1).empty() && once.cuts(2).empty());
  Decomposition many = once;
  for (int k = 0; k < 10; ++k)
    many = many.rebalanced(h);
  EXPECT_NEAR(many.cuts(0)[0], 0.125, 1e-3);
  EXPECT_NEAR(many.cuts(0)[1], 0.25, 1e-3);
  EXPECT_NEAR(many.cuts(0)[2], 0.375, 1e-3);
  // Each slab now holds a quarter of the points.
  std::vector<int> held(4, 0);
  for (double x : xs)
    ++held[many.owner({x, 0.5, 0.5})];
  for (int c : held)
    EXPECT_NEAR(c, 25000, 200);
}

// A point within half a range of its old sub-domain (a particle that moved less than half the
// skin since the last build) has a new owner adjacent to (or the same as) its old one: the
// migration, which sends to adjacent ranks only, can move it.
TEST(Rebalance, AParticleMovesAtMostToAnAdjacentSubDomain) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  Decomposition d = four_slabs_in_x();
  for (int round = 0; round < 20; ++round) {
    std::vector<double> xs; // clustered somewhere new each round
    const double c = u(rng), w = 0.02 + 0.3 * u(rng);
    for (int k = 0; k < 5000; ++k)
      xs.push_back(std::clamp(c + w * (u(rng) - 0.5), 0.0, 1.0));
    const Decomposition next = d.rebalanced(histogram_x(xs, 0, 1));
    for (int k = 0; k < 20000; ++k) {
      const double x = -0.1 + 1.2 * u(rng);
      const int old_owner = d.owner({x, 0.5, 0.5});
      for (const double moved : {x - 0.5 * d.range() * u(rng), x + 0.5 * d.range() * u(rng)}) {
        const int new_owner = next.owner({moved, 0.5, 0.5});
        ASSERT_LE(std::abs(next.coords(new_owner)[0] - d.coords(old_owner)[0]), 1)
            << "round " << round << ": x " << moved;
      }
    }
    for (std::size_t k = 0; k + 1 < next.cuts(0).size(); ++k)
      ASSERT_GE(next.cuts(0)[k + 1] - next.cuts(0)[k], next.range() - 1e-12); // never too thin
    d = next;
  }
}

// Everything at one point: the quantiles coincide, which would make slabs thinner than the
// range; those cuts stay where they are.
TEST(Rebalance, NoSlabBecomesThinnerThanTheRange) {
  const Decomposition d = four_slabs_in_x();
  const Decomposition next = d.rebalanced(histogram_x(std::vector<double>(1000, 0.3), 0, 1));
  for (std::size_t k = 0; k + 1 < next.cuts(0).size(); ++k)
    EXPECT_GE(next.cuts(0)[k + 1] - next.cuts(0)[k], d.range() - 1e-12);
}

} // namespace
