//! The [parallel] table (read_parallel.hpp).
#include "scene/read_parallel.hpp"

namespace rolldem::scene {

using namespace reader;

namespace {
// More sub-domains than any machine has ranks (and their product stays an int).
constexpr int kMaxRanks = 1 << 20;
} // namespace

void read_parallel(const Reporter& rep, const std::string& source, const Fields& top,
                   ParallelSection& out) {
  const auto section = top.maybe("parallel");
  if (!section)
    return;
  const Fields f(rep, table_of(*section), "parallel", {"ranks_grid", "rebalance_above"});
  f.opt("rebalance_above", out.rebalance_above, Number{kNonNegative});
  const auto v = f.maybe("ranks_grid");
  if (!v)
    return;
  const toml::array& a = array_of(*v, 3, "integers");
  std::array<int, 3> grid{};
  long long product = 1;
  for (std::size_t k = 0; k < 3; ++k) {
    grid[k] = Integer{1, kMaxRanks}(v->at(k, *a.get(k)));
    product *= grid[k];
  }
  if (product > kMaxRanks)
    v->fail("makes " + std::to_string(product) + " sub-domains; at most " +
            std::to_string(kMaxRanks));
  out.ranks_grid = grid;
  const Location at = where(v->node);
  out.ranks_grid_where = source;
  if (at.line > 0)
    out.ranks_grid_where += ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
  out.ranks_grid_where += ": parallel.ranks_grid";
}

} // namespace rolldem::scene
