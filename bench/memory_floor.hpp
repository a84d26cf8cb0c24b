// How far a push step is from the memory floor: an estimate of the bytes a step moves per
// particle, counted from the Views each launch reads and writes (kernels/particle_forces.hpp,
// pair_forces.hpp), and the bandwidth one STREAM-like triad reaches in the same process, so that
// bench_push can print bytes per particle-step, the bandwidth the step implies, and its fraction
// of the triad's. An estimate, not a measurement: it assumes every access misses the caches
// once (so it is an upper bound on the traffic) and that a write to a line not yet in cache
// first reads it (write-allocate).
#pragma once
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <vector>

namespace rolldem::bench {

struct StepTraffic {
  double per_particle = 0; // bytes per particle of the particle launch (rows, fields)
  double per_slot = 0;     // bytes per slot of the pair launch and the sums
  double slots_per_particle = 0;
  double total() const { return per_particle + per_slot * slots_per_particle; }
};

// S, F: the state and force scalars' sizes; friction, spring: the instantiation's histories
// and results; slots_per_particle: the half list's mean row length.
inline StepTraffic step_traffic(int S, int F, bool friction, bool spring,
                                double slots_per_particle) {
  StepTraffic t;
  const double row = 24.0 * S;    // the pair_state row: read by the launches, rewritten (predict)
  t.per_particle = 4.0 * S        // radius, mass, 1/m, 1/I
                   + 4 + 8 + 4    // wall_near; row offset and count; column offset
                   + 3.0 * S      // x_build (the skin check)
                   + 2 * row      // the row, read and written
                   + 2 * (6.0 * F // force, torque: written (+ allocate)
                          + 9.0 * S); // x, v, omega: written (+ allocate)
  const int vectors = 1 + (friction ? 1 : 0) + (spring ? 1 : 0); // force, n x f_t, rolling
  t.per_slot = 4 + 4 + 4                     // owner, neighbour, its column entry
               + 2 * 3.0 * F * (vectors - 1) // shear, spring: read and written
               + 4 * 3.0 * F * vectors;      // results: written (+ allocate), row and column reads
  t.slots_per_particle = slots_per_particle;
  return t;
}

// Bytes per second of a = b + s c over three arrays of `mb` MB each (far beyond the caches),
// best of `rounds`, on the execution space's threads; counted as 3 arrays moved (plus a's
// write-allocate: 4 in all), as STREAM counts 3.
template <class ExecSpace>
double triad_bandwidth(int mb = 128, int rounds = 5) {
  const int n = mb * (1 << 20) / 8;
  Kokkos::View<double*, typename ExecSpace::memory_space> a("triad_a", n), b("triad_b", n),
      c("triad_c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  double best = 0;
  for (int r = 0; r < rounds; ++r) {
    Kokkos::fence();
    Kokkos::Timer timer;
    Kokkos::parallel_for(
        "rolldem::bench::triad", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int i) { a(i) = b(i) + 0.5 * c(i); });
    Kokkos::fence();
    best = std::max(best, 3.0 * 8.0 * n / timer.seconds());
  }
  return best;
}

} // namespace rolldem::bench
