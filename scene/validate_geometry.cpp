// Overlap checks for a parsed scene: plane walls by brute force (few walls), particle pairs with a
// hierarchical uniform grid hash so that tens of thousands of particles check in milliseconds.
#include "scene/validate_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rolldem::scene::detail {

std::optional<WallOverlap> find_wall_overlap(const Scene& scene) {
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    const Particle& p = scene.particles[i];
    for (std::size_t w = 0; w < scene.walls.size(); ++w) {
      const Wall& wall = scene.walls[w];
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d += (p.position[k] - wall.point[k]) * wall.normal[k];
      if (d < kWallClearance * p.radius)
        return WallOverlap{i, w, d};
    }
  }
  return std::nullopt;
}

namespace {

using Cell = std::array<std::int64_t, 3>;

// Grid level L has cells of size 2 * r_min * 2^L and holds the particles with 2r <= cell size, so
// a particle's partners on its own or a coarser level lie in the 3x3x3 cells around its centre.
struct CellKey {
  int level;
  Cell cell;
  bool operator==(const CellKey& o) const { return level == o.level && cell == o.cell; }
};

// Cell -> singly linked list of its particles, in an open-addressing hash table. Plain loops
// rather than std containers of tuples keep Debug builds fast too.
class CellTable {
public:
  explicit CellTable(std::size_t n) : next_(n, -1) {
    std::size_t cap = 16;
    while (cap < 2 * n)
      cap *= 2;
    slots_.resize(cap);
    mask_ = cap - 1;
  }
  void insert(const CellKey& key, std::int64_t particle) {
    Slot& s = slots_[probe(key)];
    if (s.head < 0)
      s.key = key;
    next_[particle] = s.head;
    s.head = particle;
  }
  std::int64_t head(const CellKey& key) const { return slots_[probe(key)].head; } // -1 = empty
  std::int64_t next(std::int64_t particle) const { return next_[particle]; }

private:
  struct Slot {
    CellKey key{};
    std::int64_t head = -1;
  };
  std::size_t probe(const CellKey& key) const {
    std::uint64_t h = static_cast<std::uint64_t>(key.level) * 0x27d4eb2f165667c5ULL;
    for (std::int64_t c : key.cell)
      h = (h ^ static_cast<std::uint64_t>(c)) * 0x9e3779b97f4a7c15ULL;
    h ^= h >> 32;
    std::size_t i = h & mask_;
    while (slots_[i].head >= 0 && !(slots_[i].key == key))
      i = (i + 1) & mask_;
    return i;
  }
  std::vector<Slot> slots_;
  std::vector<std::int64_t> next_;
  std::size_t mask_ = 0;
};

// Clamped so that absurd coordinates (e.g. 1e300 next to 1e-300 radii) cannot overflow the cast;
// clamped cells merely hold more candidates, every candidate is still checked exactly.
std::int64_t cell_coord(double x, double origin, double size) {
  constexpr double kLimit = 1.0e15;
  double q = std::floor((x - origin) / size);
  if (!(q > -kLimit))
    q = -kLimit; // also catches NaN
  if (!(q < kLimit))
    q = kLimit;
  return static_cast<std::int64_t>(q);
}

} // namespace

std::optional<PairOverlap> find_pair_overlap(const std::vector<Particle>& particles,
                                             double fraction) {
  const std::size_t n = particles.size();
  if (n < 2)
    return std::nullopt;

  double r_min = particles[0].radius;
  Vec3d origin = particles[0].position;
  for (const Particle& p : particles) {
    r_min = std::min(r_min, p.radius);
    for (int k = 0; k < 3; ++k)
      origin[k] = std::min(origin[k], p.position[k]);
  }
  auto cell_size = [&](int level) { return std::ldexp(2 * r_min, level); };
  auto cell_of = [&](const Particle& p, int level) {
    const double size = cell_size(level);
    return Cell{cell_coord(p.position[0], origin[0], size),
                cell_coord(p.position[1], origin[1], size),
                cell_coord(p.position[2], origin[2], size)};
  };

  std::vector<int> level_of(n);
  std::vector<int> levels; // the levels in use, ascending
  CellTable table(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Particle& p = particles[i];
    // 2100 levels span every ratio of positive doubles; the cap keeps the cast defined.
    const double log_ratio = std::log2(p.radius / r_min);
    int level = log_ratio < 2100 ? std::max(0, static_cast<int>(std::ceil(log_ratio))) : 2100;
    while (level > 0 && cell_size(level - 1) >= 2 * p.radius)
      --level; // undo log2 rounding
    while (cell_size(level) < 2 * p.radius)
      ++level;
    level_of[i] = level;
    table.insert(CellKey{level, cell_of(p, level)}, static_cast<std::int64_t>(i));
    if (std::find(levels.begin(), levels.end(), level) == levels.end())
      levels.push_back(level);
  }
  std::sort(levels.begin(), levels.end());

  // Every pair is seen from its particle on the finer (or same) level; keep the smallest (i, j)
  // so that the reported pair does not depend on the grid.
  std::optional<PairOverlap> best;
  for (std::size_t i = 0; i < n; ++i) {
    const Particle& a = particles[i];
    for (int level : levels) {
      if (level < level_of[i])
        continue;
      const Cell c = cell_of(a, level);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const CellKey key{level, Cell{c[0] + dx, c[1] + dy, c[2] + dz}};
            for (std::int64_t j = table.head(key); j >= 0; j = table.next(j)) {
              if (static_cast<std::size_t>(j) == i)
                continue;
              const Particle& b = particles[j];
              const double ex = a.position[0] - b.position[0], ey = a.position[1] - b.position[1],
                           ez = a.position[2] - b.position[2];
              const double overlap = a.radius + b.radius - std::sqrt(ex * ex + ey * ey + ez * ez);
              if (!(overlap > fraction * std::min(a.radius, b.radius)))
                continue;
              const std::size_t first = std::min<std::size_t>(i, j);
              const std::size_t second = std::max<std::size_t>(i, j);
              if (!best || first < best->first || (first == best->first && second < best->second))
                best = PairOverlap{first, second, overlap};
            }
          }
    }
  }
  return best;
}

} // namespace rolldem::scene::detail
