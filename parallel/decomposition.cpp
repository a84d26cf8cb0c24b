//! The domain decomposition (decomposition.hpp).
#include "parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

namespace rolldem::parallel {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The width of a sub-domain along `axis` in a box of edge `length` cut into n slabs.
double width(double length, int n) {
  return length / n;
}

// Every factorization nx ny nz = ranks, in lexicographic order.
std::vector<Int3> factorizations(int ranks) {
  std::vector<Int3> out;
  for (int nx = 1; nx <= ranks; ++nx) {
    if (ranks % nx != 0)
      continue;
    for (int ny = 1; ny <= ranks / nx; ++ny)
      if ((ranks / nx) % ny == 0)
        out.push_back({nx, ny, ranks / nx / ny});
  }
  return out;
}

bool fits(const Int3& grid, const Vec3d& length, double range) {
  for (int a = 0; a < 3; ++a)
    if (grid[a] > 1 && width(length[a], grid[a]) < range)
      return false;
  return true;
}

} // namespace

std::string grid_text(const Int3& g) {
  return std::to_string(g[0]) + " x " + std::to_string(g[1]) + " x " + std::to_string(g[2]);
}

double SubDomain::distance2(const Vec3d& x) const {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = x[a] < lo[a] ? lo[a] - x[a] : (x[a] > hi[a] ? x[a] - hi[a] : 0.0);
    d2 += d * d;
  }
  return d2;
}

int vertical_axis(const Vec3d& g) {
  int axis = -1;
  double best = 0;
  for (int a = 0; a < 3; ++a)
    if (std::abs(g[a]) > best) {
      best = std::abs(g[a]);
      axis = a;
    }
  return axis;
}

double cut_surface(const Int3& grid, const Vec3d& length) {
  return (grid[0] - 1) * length[1] * length[2] + (grid[1] - 1) * length[0] * length[2] +
         (grid[2] - 1) * length[0] * length[1];
}

Int3 choose_grid(const Vec3d& length, int ranks, double range, const Vec3d& gravity) {
  if (ranks < 1)
    throw DecompositionError("parallel: the rank count must be >= 1 (got " + std::to_string(ranks) +
                             ")");
  const int up = vertical_axis(gravity);
  std::optional<Int3> best;
  std::tuple<bool, double, int, int> best_key{};
  for (const Int3& g : factorizations(ranks)) {
    if (!fits(g, length, range))
      continue;
    const std::tuple<bool, double, int, int> key{up >= 0 && g[up] > 1, cut_surface(g, length),
                                                 -g[0], -g[1]};
    if (!best || key < best_key) {
      best = g;
      best_key = key;
    }
  }
  if (!best) {
    Int3 most{};
    for (int a = 0; a < 3; ++a)
      most[a] = std::max(1, static_cast<int>(std::floor(length[a] / range)));
    throw DecompositionError("parallel: no grid of " + std::to_string(ranks) +
                             " sub-domains fits the " + num(length[0]) + " x " + num(length[1]) +
                             " x " + num(length[2]) +
                             " m box with every sub-domain at least the interaction range " +
                             num(range) + " m (2 r_max + skin) wide; at most " + grid_text(most) +
                             " sub-domains fit: run on fewer ranks");
  }
  return *best;
}

Decomposition Decomposition::make(const DecompositionRequest& r) {
  Vec3d length{};
  for (int a = 0; a < 3; ++a) {
    if (!(r.hi[a] >= r.lo[a]) || !std::isfinite(r.lo[a]) || !std::isfinite(r.hi[a]))
      throw DecompositionError("parallel: the box to decompose is empty or not finite along " +
                               std::string(kAxis[a]) + " ([" + num(r.lo[a]) + ", " + num(r.hi[a]) +
                               "])");
    length[a] = r.hi[a] - r.lo[a];
  }
  if (!(r.range > 0) || !std::isfinite(r.range))
    throw DecompositionError("parallel: the interaction range must be > 0 (got " + num(r.range) +
                             ")");
  Decomposition d;
  d.lo_ = r.lo;
  d.hi_ = r.hi;
  d.range_ = r.range;
  d.periodic_ = r.periodic;
  if (r.grid) {
    const Int3& g = *r.grid;
    for (int a = 0; a < 3; ++a)
      if (g[a] < 1)
        throw DecompositionError(r.grid_where + ": every entry must be >= 1 (got [" +
                                 std::to_string(g[0]) + ", " + std::to_string(g[1]) + ", " +
                                 std::to_string(g[2]) + "])");
    const long product = static_cast<long>(g[0]) * g[1] * g[2];
    if (product != r.ranks)
      throw DecompositionError(r.grid_where + ": " + grid_text(g) + " makes " +
                               std::to_string(product) + " sub-domains but the run has " +
                               std::to_string(r.ranks) + " rank" + (r.ranks == 1 ? "" : "s") +
                               " (the product of the entries must be the rank count)");
    for (int a = 0; a < 3; ++a)
      if (g[a] > 1 && width(length[a], g[a]) < r.range)
        throw DecompositionError(
            r.grid_where + ": sub-domains " + num(width(length[a], g[a])) + " m wide along " +
            kAxis[a] + " (" + num(length[a]) + " m / " + std::to_string(g[a]) +
            ") are thinner than the interaction range " + num(r.range) +
            " m (2 r_max + skin); at most " +
            std::to_string(std::max(1, static_cast<int>(std::floor(length[a] / r.range)))) +
            " fit along " + kAxis[a]);
    d.grid_ = g;
  } else {
    d.grid_ = choose_grid(length, r.ranks, r.range, r.gravity);
  }
  for (int a = 0; a < 3; ++a)
    for (int k = 1; k < d.grid_[a]; ++k)
      d.cuts_[a].push_back(r.lo[a] + length[a] * k / d.grid_[a]);
  return d;
}

int AxisHistograms::bin(int a, double v) const {
  const int nb = static_cast<int>(bins[a].size());
  const double len = hi[a] - lo[a];
  if (nb == 0)
    return -1;
  if (!(len > 0) || !(v > lo[a]))
    return 0;
  return std::min(nb - 1, static_cast<int>((v - lo[a]) / len * nb));
}

namespace {
// The coordinate along axis a below which a fraction q of h's particles lie (linear in a bin).
double quantile(const AxisHistograms& h, int a, double q) {
  const auto& b = h.bins[a];
  double total = 0;
  for (double c : b)
    total += c;
  const double want = q * total, width = (h.hi[a] - h.lo[a]) / static_cast<double>(b.size());
  double below = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (below + b[k] >= want && b[k] > 0)
      return h.lo[a] + width * (static_cast<double>(k) + (want - below) / b[k]);
    below += b[k];
  }
  return h.hi[a];
}
} // namespace

Decomposition Decomposition::rebalanced(const AxisHistograms& h) const {
  Decomposition d = *this;
  for (int a = 0; a < 3; ++a) {
    const int n = grid_[a];
    if (n < 2 || h.bins[a].empty() || !(h.hi[a] > h.lo[a]))
      continue;
    const std::vector<double>& c = cuts_[a];
    std::vector<double> next(c);
    for (int k = 0; k < n - 1; ++k) {
      // Within the two slabs cut k divides now, a range from their far faces.
      const double lo = k > 0 ? c[k - 1] + range_ : -std::numeric_limits<double>::infinity();
      const double hi = k < n - 2 ? c[k + 1] - range_ : std::numeric_limits<double>::infinity();
      const double want = quantile(h, a, static_cast<double>(k + 1) / n);
      next[k] = lo <= hi ? std::clamp(want, lo, hi) : c[k];
    }
    bool thick = true; // no inner slab thinner than the range
    for (int k = 0; k + 1 < n - 1; ++k)
      thick &= next[k + 1] - next[k] >= range_;
    if (thick)
      d.cuts_[a] = next;
  }
  return d;
}

Int3 Decomposition::coords(int rank) const {
  return {rank % grid_[0], rank / grid_[0] % grid_[1], rank / (grid_[0] * grid_[1])};
}

SubDomain Decomposition::bounds(int rank) const {
  const Int3 c = coords(rank);
  constexpr double inf = std::numeric_limits<double>::infinity();
  SubDomain s{};
  for (int a = 0; a < 3; ++a) {
    s.lo[a] = c[a] == 0 ? -inf : cuts_[a][c[a] - 1];
    s.hi[a] = c[a] == grid_[a] - 1 ? inf : cuts_[a][c[a]];
  }
  return s;
}

SubDomain Decomposition::periodic_bounds(int rank) const {
  SubDomain s = bounds(rank);
  const Int3 c = coords(rank);
  for (int a = 0; a < 3; ++a)
    if (periodic_[a]) {
      if (c[a] == 0)
        s.lo[a] = lo_[a];
      if (c[a] == grid_[a] - 1)
        s.hi[a] = hi_[a];
    }
  return s;
}

int Decomposition::owner(const Vec3d& x) const {
  Int3 c{};
  for (int a = 0; a < 3; ++a) // the number of cut planes at or below x: its slab
    c[a] = static_cast<int>(std::upper_bound(cuts_[a].begin(), cuts_[a].end(), x[a]) -
                            cuts_[a].begin());
  return rank_of(c);
}

std::vector<int> Decomposition::neighbors(int rank) const {
  const Int3 c = coords(rank);
  std::vector<int> out;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        Int3 n{c[0] + dx, c[1] + dy, c[2] + dz};
        if ((dx | dy | dz) == 0)
          continue;
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (periodic_[a]) // the far slab across the periodic face
            n[a] = (n[a] + grid_[a]) % grid_[a];
          inside &= n[a] >= 0 && n[a] < grid_[a];
        }
        if (inside && rank_of(n) != rank)
          out.push_back(rank_of(n));
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end()); // 2 slabs: one neighbour, both sides
  return out;
}

} // namespace rolldem::parallel
