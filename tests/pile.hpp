// A deterministic pile for the MPI layer's tests (tests/test_ghost_plan.cpp and the mpirun
// smoke test): spheres of radius in [0.8, 1.2] r, one at a uniformly random point of each cell
// of a lattice of spacing 2.1 r, nx x ny x nz cells from the origin. Geometry only (some
// overlap): the distances to a cut plane and between centres take every value, so a ghost rule
// that is a little too short or too long shows.
#pragma once
#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace rolldem::test {

struct Pile {
  std::vector<std::array<double, 3>> x;
  std::vector<double> radius;
  double r_max = 0, skin = 0;
  std::array<double, 3> lo{}, hi{}; // bounding box of the centres
  int size() const { return static_cast<int>(x.size()); }
  double range() const { return 2 * r_max + skin; }
};

inline Pile make_pile(int nx, int ny, int nz, double r = 0.002, unsigned seed = 27) {
  Pile p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> radius(0.8 * r, 1.2 * r), jitter(-1.05 * r, 1.05 * r);
  const double h = 2.1 * r;
  double r_min = 1e300;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double ri = radius(rng);
        p.x.push_back({(i + 0.5) * h + jitter(rng), (j + 0.5) * h + jitter(rng),
                       (k + 0.5) * h + jitter(rng)});
        p.radius.push_back(ri);
        p.r_max = std::max(p.r_max, ri);
        r_min = std::min(r_min, ri);
      }
  p.skin = 0.25 * r_min; // the default skin_fraction
  p.lo = p.hi = p.x[0];
  for (const auto& c : p.x)
    for (int a = 0; a < 3; ++a) {
      p.lo[a] = std::min(p.lo[a], c[a]);
      p.hi[a] = std::max(p.hi[a], c[a]);
    }
  return p;
}

} // namespace rolldem::test
