// Migration in one process (parallel/migration.hpp), on every backend and precision: a pile split
// into sub-domains, every particle moved by less than half the skin, the leavers packed with
// every field of the particle field list and delivered to their new owners; then every particle
// is owned exactly once, by the rank whose sub-domain holds its centre, with every field bit for
// bit. The fields are visited through the list itself, so a field added to it is checked too.
#include "backends.hpp"
#include "parallel/migration.hpp"
#include "pile.hpp"

#include <map>

namespace {

using namespace rolldem;
using namespace rolldem::parallel;
using rolldem::test::make_pile;
using rolldem::test::Pile;

template <class Exec>
class MigrationTest : public ::testing::Test {};
TYPED_TEST_SUITE(MigrationTest, rolldem::test::Backends, BackendNames);

Decomposition decompose(const Pile& p, const Int3& grid) {
  DecompositionRequest r;
  r.lo = p.lo;
  r.hi = p.hi;
  r.ranks = grid[0] * grid[1] * grid[2];
  r.grid = grid;
  r.range = p.range();
  return Decomposition::make(r);
}

// The value every field but x and id holds for particle `id`: distinct per field and component
// after the cast to the field's type, and not exact in float (so a double field that went
// through a float on the way shows).
double value(int id, int field, int c) {
  return id * 64.0 + field * 4.0 + c + 0.1;
}

template <class V>
void fill_field(V& h, int m, int id, int field) {
  using T = typename V::non_const_value_type;
  if constexpr (V::rank == 1) {
    h(m) = static_cast<T>(value(id, field, 0));
  } else {
    for (int c = 0; c < static_cast<int>(h.extent(1)); ++c)
      h(m, c) = static_cast<T>(value(id, field, c));
  }
}

template <class Exec, class P>
using Particles = ParticleViews<Kokkos::Device<Exec, typename Exec::memory_space>, P>;

// A rank's particles: ids (ascending) with positions x, every other field value(id, ...).
template <class Exec, class P>
Particles<Exec, P> make_particles(const std::vector<int>& ids,
                                  const std::vector<std::array<double, 3>>& x) {
  Particles<Exec, P> p(static_cast<int>(ids.size()));
  auto h = p.create_mirror_view();
  for (std::size_t m = 0; m < ids.size(); ++m) {
    int field = 0;
    for_each_particle_field(
        [&](const char*, auto& v) { fill_field(v, static_cast<int>(m), ids[m], field++); }, h);
    for (int a = 0; a < 3; ++a)
      h.x(m, a) = static_cast<typename P::state>(x[ids[m]][a]);
    h.id(m) = ids[m];
  }
  for_each_particle_field([](const char*, auto& v, const auto& m) { Kokkos::deep_copy(v, m); }, p,
                          h);
  return p;
}

// After the migration: every particle once, owned where its centre is, every field intact.
template <class Exec, class P>
void check_after(const std::vector<Particles<Exec, P>>& ranks, const Decomposition& d,
                 const std::vector<std::array<double, 3>>& x) {
  std::vector<int> seen(x.size(), 0);
  for (int r = 0; r < d.ranks(); ++r) {
    auto h = ranks[r].create_mirror_view();
    for_each_particle_field([](const char*, auto& m, const auto& v) { Kokkos::deep_copy(m, v); }, h,
                            ranks[r]);
    for (int m = 0; m < h.n; ++m) {
      const int id = h.id(m);
      ASSERT_TRUE(id >= 0 && id < static_cast<int>(x.size()));
      ++seen[id];
      std::array<double, 3> xm{};
      for (int a = 0; a < 3; ++a) {
        xm[a] = h.x(m, a);
        ASSERT_EQ(h.x(m, a), static_cast<typename P::state>(x[id][a])) << "id " << id;
      }
      ASSERT_EQ(d.owner(xm), r) << "id " << id << " on the wrong rank";
      int field = 0;
      for_each_particle_field(
          [&](const char* name, const auto& v) {
            using V = std::decay_t<decltype(v)>;
            using T = typename V::non_const_value_type;
            const int f = field++;
            if (std::string(name) == "x" || std::string(name) == "id")
              return;
            if constexpr (V::rank == 1) {
              ASSERT_EQ(v(m), static_cast<T>(value(id, f, 0))) << name << " of id " << id;
            } else {
              for (int c = 0; c < static_cast<int>(v.extent(1)); ++c)
                ASSERT_EQ(v(m, c), static_cast<T>(value(id, f, c))) << name << " of id " << id;
            }
          },
          h);
    }
  }
  for (std::size_t id = 0; id < x.size(); ++id)
    ASSERT_EQ(seen[id], 1) << "particle " << id << " owned " << seen[id] << " times";
}

// Splits the pile by its positions, moves every particle by less than half the skin, migrates;
// returns how many particles changed rank.
template <class Exec, class P>
int migrate_pile(const Int3& grid) {
  using Device = Kokkos::Device<Exec, typename Exec::memory_space>;
  using Buffer = Kokkos::View<double**, Kokkos::LayoutRight, Device>;
  const Pile pile = make_pile(16, 16, 6);
  const Decomposition d = decompose(pile, grid);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::array<double, 3>> moved = pile.x;
  for (auto& c : moved) { // |dx| < skin / 2
    const double s = 0.999 * 0.5 * pile.skin / std::sqrt(3.0);
    for (int a = 0; a < 3; ++a)
      c[a] += s * u(rng);
  }
  std::vector<std::vector<int>> ids(d.ranks());
  for (int i = 0; i < pile.size(); ++i)
    ids[d.owner(pile.x[i])].push_back(i);
  std::vector<Particles<Exec, P>> before, after;
  std::vector<MigrationPlan<Device>> plans;
  std::map<std::pair<int, int>, Buffer> sent; // (from, to) -> rows
  int migrants = 0;
  for (int r = 0; r < d.ranks(); ++r) {
    before.push_back(make_particles<Exec, P>(ids[r], moved));
    plans.push_back(make_migration_plan(d, r, before[r].x, before[r].n, Exec()));
    const auto& plan = plans[r];
    EXPECT_EQ(static_cast<int>(plan.stay.extent(0)) + plan.offset.back(), before[r].n);
    for (std::size_t k = 0; k < plan.neighbors.size(); ++k) {
      Buffer b("sent", plan.count(k), particle_row_width(before[r]));
      pack_particles(before[r], plan.rows_for(k), b, Exec());
      sent[{r, plan.neighbors[k]}] = b;
      migrants += plan.count(k);
    }
  }
  for (int r = 0; r < d.ranks(); ++r) {
    std::vector<Buffer> received;
    for (int a : d.neighbors(r))
      received.push_back(sent.at({a, r}));
    after.push_back(assemble_particles(before[r], plans[r].stay, received, Exec()));
  }
  check_after<Exec, P>(after, d, moved);
  return migrants;
}

TYPED_TEST(MigrationTest, EveryFieldArrivesAtTheNewOwner) {
  for (const Int3& grid : {Int3{2, 1, 1}, Int3{2, 2, 1}, Int3{2, 2, 2}}) {
    SCOPED_TRACE(grid_text(grid));
    EXPECT_GT((migrate_pile<TypeParam, DoublePrecision>(grid)), 0);
    EXPECT_GT((migrate_pile<TypeParam, MixedPrecision>(grid)), 0);
    EXPECT_GT((migrate_pile<TypeParam, FloatPrecision>(grid)), 0);
  }
}

TYPED_TEST(MigrationTest, ARowHoldsEveryFieldOfTheList) {
  Particles<TypeParam, DoublePrecision> p(3);
  int expect = 0;
  for_each_particle_field(
      [&](const char*, const auto& v) {
        expect += std::decay_t<decltype(v)>::rank == 1 ? 1 : static_cast<int>(v.extent(1));
      },
      p);
  EXPECT_EQ(particle_row_width(p), expect);
  EXPECT_EQ(particle_row_width(p),
            27); // x v omega force torque x_ref image, 6 scalars (today's list)
}

TYPED_TEST(MigrationTest, AParticleBeyondTheAdjacentSubDomainsIsAnError) {
  const Pile pile = make_pile(16, 4, 4);
  const Decomposition d = decompose(pile, {4, 1, 1});
  std::vector<std::array<double, 3>> x = pile.x;
  std::vector<int> ids;
  for (int i = 0; i < pile.size(); ++i)
    if (d.owner(pile.x[i]) == 0)
      ids.push_back(i);
  x[ids[0]][0] = d.cuts(0)[1] + 1e-6; // in rank 2: two sub-domains away
  const auto p = make_particles<TypeParam, DoublePrecision>(ids, x);
  try {
    make_migration_plan(d, 0, p.x, p.n, TypeParam());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1 particle(s) of rank 0 are beyond its adjacent"),
              std::string::npos)
        << e.what();
  }
}

} // namespace
